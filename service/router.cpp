#include "service/router.h"

#include <vector>

namespace jp::service {
namespace {

struct RouteSpec {
  const char* method;
  const char* pattern;  // segments; "{id}" matches one non-empty segment
  RouteId id;
};

constexpr RouteSpec kRoutes[] = {
    {"POST", "/v1/orders", RouteId::kCreateOrder},
    {"GET", "/v1/jobs", RouteId::kListJobs},
    {"GET", "/v1/jobs/{id}", RouteId::kGetJob},
    {"DELETE", "/v1/jobs/{id}", RouteId::kDeleteJob},
    {"POST", "/v1/jobs/{id}/cancel", RouteId::kCancelJob},
    {"GET", "/v1/jobs/{id}/events", RouteId::kJobEvents},
    {"GET", "/healthz", RouteId::kHealthz},
    {"GET", "/readyz", RouteId::kReadyz},
    {"GET", "/metrics", RouteId::kMetrics},
    {"GET", "/openapi.yaml", RouteId::kOpenApi},
};

std::vector<std::string_view> Segments(std::string_view path) {
  std::vector<std::string_view> out;
  // A path must start with '/'; an empty segment (trailing or double slash) never matches.
  if (path.empty() || path[0] != '/') return {};
  path.remove_prefix(1);
  while (true) {
    std::size_t slash = path.find('/');
    out.push_back(path.substr(0, slash));
    if (slash == std::string_view::npos) break;
    path.remove_prefix(slash + 1);
  }
  return out;
}

// True when `path` fits `pattern`; the {id} segment goes to *param.
bool Matches(std::string_view pattern, const std::vector<std::string_view>& path,
             std::string* param) {
  std::vector<std::string_view> want = Segments(pattern);
  if (want.size() != path.size()) return false;
  for (std::size_t i = 0; i < want.size(); ++i) {
    if (path[i].empty()) return false;
    if (want[i] == "{id}") {
      *param = std::string(path[i]);
    } else if (want[i] != path[i]) {
      return false;
    }
  }
  return true;
}

}  // namespace

const char* RouteTemplate(RouteId id) {
  for (const RouteSpec& r : kRoutes) {
    if (r.id == id) return r.pattern;
  }
  return "unmatched";
}

RouteMatch Route(std::string_view method, std::string_view path) {
  RouteMatch match;
  std::vector<std::string_view> segments = Segments(path);
  for (const RouteSpec& r : kRoutes) {
    std::string param;
    if (!Matches(r.pattern, segments, &param)) continue;
    if (match.label_route == RouteId::kNone) match.label_route = r.id;
    if (method == r.method) {
      match.id = r.id;
      match.label_route = r.id;
      match.job_id = std::move(param);
      match.allow.clear();
      return match;
    }
    if (!match.allow.empty()) match.allow += ", ";
    match.allow += r.method;
  }
  match.error_status = match.allow.empty() ? 404 : 405;
  return match;
}

}  // namespace jp::service
