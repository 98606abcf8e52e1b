// Maps (method, path) to a route: a pure function, no sockets. 404 and 405 (+ Allow) are decided
// here so every handler can assume its method and path shape.
#pragma once

#include <string>
#include <string_view>

namespace jp::service {

enum class RouteId {
  kNone,  // no route matched (404) or wrong method (405)
  kCreateOrder,
  kListJobs,
  kGetJob,
  kDeleteJob,
  kCancelJob,
  kJobEvents,
  kHealthz,
  kReadyz,
  kMetrics,
  kOpenApi,
};
inline constexpr int kRouteCount = 11;

// The route template used as the metrics/log label, e.g. "/v1/jobs/{id}"; "unmatched" for kNone.
const char* RouteTemplate(RouteId id);

struct RouteMatch {
  RouteId id = RouteId::kNone;
  int error_status = 0;   // 0 on a match, else 404 or 405
  std::string allow;      // for 405: the methods the path accepts, "GET, DELETE"
  std::string job_id;     // the {id} path parameter
  // The route whose template labels this request in logs and metrics: the match, or for a 405
  // the first route with this path; kNone ("unmatched") for a 404.
  RouteId label_route = RouteId::kNone;
};

// `path` is the request target without its query string.
RouteMatch Route(std::string_view method, std::string_view path);

}  // namespace jp::service
