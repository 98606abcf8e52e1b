// JSON text for people: nested containers indented, while an array or object that holds only
// scalars and arrays of scalars stays on one line (`"position": [0, 0, 0]`, one placement per
// line). Keys keep the document's order (ordered_json).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace jp::api {

// Multi-line text without a final newline. Strings that are not valid UTF-8 are written with
// U+FFFD in their place, as elsewhere in the service.
std::string PrettyJson(const nlohmann::ordered_json& value);

}  // namespace jp::api
