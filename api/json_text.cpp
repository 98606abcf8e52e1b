#include "api/json_text.h"

#include <string>

namespace jp::api {

namespace {

// nlohmann's messages start with "[json.exception.parse_error.101] "; users need only the rest.
std::string WithoutExceptionTag(const std::string& what) {
  if (what.rfind("[json.exception.", 0) == 0) {
    std::size_t end = what.find("] ");
    if (end != std::string::npos) return what.substr(end + 2);
  }
  return what;
}

}  // namespace

std::optional<nlohmann::json> ParseJsonText(std::string_view text, int max_depth,
                                            ValidationErrors* errors) {
  using nlohmann::json;
  bool too_deep = false;
  // The parser is iterative; the callback sees each container's depth and discards anything
  // below the limit, so neither the parse nor the resulting document can grow deep.
  auto limit_depth = [&](int depth, json::parse_event_t event, json& /*parsed*/) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= max_depth) {
      too_deep = true;
      return false;
    }
    return true;
  };
  json document;
  try {
    document = json::parse(text.begin(), text.end(), limit_depth);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e400
    errors->syntax = true;
    errors->errors.push_back({"", WithoutExceptionTag(e.what())});
    return std::nullopt;
  }
  if (too_deep) {
    errors->errors.push_back(
        {"", "must not nest arrays and objects deeper than " + std::to_string(max_depth) + " levels"});
    return std::nullopt;
  }
  return document;
}

}  // namespace jp::api
