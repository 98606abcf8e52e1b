// Text -> JSON document with a nesting limit, so a hostile body cannot exhaust the stack or
// memory through depth. Used for both orders and plans.
#pragma once

#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/order_json.h"

namespace jp::api {

// Not JSON -> errors->syntax = true with the parser's message. Deeper than `max_depth` nested
// arrays/objects -> one error; a member name repeated within an object -> one error per repeat,
// at its pointer (syntax = false for both: the text is JSON, the document is refused).
std::optional<nlohmann::json> ParseJsonText(std::string_view text, int max_depth,
                                            ValidationErrors* errors);

}  // namespace jp::api
