// The JSON object body of a POST, read the one way every handler reads it: the media type, the
// size bound, the nesting bound, an object at the top; and the 422 a handler answers for one
// bad field.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "service/http/http_message.h"

namespace jp::service {

// The body as a JSON object, or nullopt with `*problem` set (415, 413, 400 or 422). With
// `empty_is_object`, an empty body reads as {} whatever its Content-Type.
std::optional<nlohmann::json> ReadJsonObjectBody(const HttpRequest& request, std::size_t max_bytes,
                                                 int max_depth, bool empty_is_object,
                                                 HttpResponse* problem);

// 422 "validation" naming the field at `pointer`.
HttpResponse InvalidField(const std::string& pointer, const std::string& message);

}  // namespace jp::service
