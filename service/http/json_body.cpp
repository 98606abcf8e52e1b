#include "service/http/json_body.h"

#include "api/json_text.h"
#include "service/http/handlers_orders.h"
#include "service/http/problem.h"

namespace jp::service {

std::optional<nlohmann::json> ReadJsonObjectBody(const HttpRequest& request, std::size_t max_bytes,
                                                 int max_depth, bool empty_is_object,
                                                 HttpResponse* problem) {
  if (empty_is_object && request.body.empty()) return nlohmann::json::object();
  if (!IsJsonMediaType(request.Header("Content-Type"))) {
    *problem = Problem(415, "unsupported-media-type", "Content-Type must be application/json");
    return std::nullopt;
  }
  if (request.body.size() > max_bytes) {
    *problem =
        Problem(413, "body-too-large", "the body is over " + std::to_string(max_bytes) + " bytes");
    return std::nullopt;
  }
  api::ValidationErrors errors;
  std::optional<nlohmann::json> doc = api::ParseJsonText(request.body, max_depth, &errors);
  if (!doc) {
    *problem = errors.syntax ? Problem(400, "malformed-json", errors.Summary())
                             : Problem(422, "validation", "the body is invalid", errors.errors);
    return std::nullopt;
  }
  if (!doc->is_object()) {
    *problem =
        Problem(422, "validation", "the body must be an object", {{"", "must be an object"}});
    return std::nullopt;
  }
  return doc;
}

HttpResponse InvalidField(const std::string& pointer, const std::string& message) {
  return Problem(422, "validation", pointer + ": " + message, {{pointer, message}});
}

}  // namespace jp::service
