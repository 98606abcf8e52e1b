#include "service/http/router.h"

#include <algorithm>
#include <iterator>
#include <string_view>
#include <vector>

#include "service/http/http_message.h"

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
    {"GET", "/v1/jobs/{id}/packlist.xml", RouteId::kGetPackList},
    {"GET", "/healthz", RouteId::kHealthz},
    {"GET", "/readyz", RouteId::kReadyz},
    {"GET", "/metrics", RouteId::kMetrics},
    {"GET", "/openapi.yaml", RouteId::kOpenApi},
    {"POST", "/v1/sessions", RouteId::kCreateSession},
    {"GET", "/v1/sessions/{id}", RouteId::kGetSession},
    {"DELETE", "/v1/sessions/{id}", RouteId::kDeleteSession},
    {"POST", "/v1/sessions/{id}/arrivals", RouteId::kSessionArrival},
    {"POST", "/v1/sessions/{id}/bins/close", RouteId::kCloseSessionBin},
    {"POST", "/v1/cells", RouteId::kCreateCell},
    {"GET", "/v1/cells", RouteId::kListCells},
    {"GET", "/v1/cells/{id}", RouteId::kGetCell},
    {"DELETE", "/v1/cells/{id}", RouteId::kDeleteCell},
    {"POST", "/v1/jobs/{id}/executions", RouteId::kCreateExecution},
    {"GET", "/v1/executions/{id}", RouteId::kGetExecution},
    {"DELETE", "/v1/executions/{id}", RouteId::kDeleteExecution},
    {"POST", "/v1/executions/{id}/cancel", RouteId::kCancelExecution},
    {"GET", "/v1/executions/{id}/trajectory", RouteId::kExecutionTrajectory},
    {"POST", "/v1/executions/{id}/observations", RouteId::kPostObservation},
    {"GET", "/v1/jobs/{id}/bins/{k}.png", RouteId::kGetBinPng},
    {"GET", "/v1/jobs/{id}/bins/{k}.svg", RouteId::kGetBinSvg},
    // The viewer (handlers_viewer.h): its page at "/viewer/" ("/viewer" redirects), its files.
    {"GET", "/viewer/", RouteId::kViewer},
    {"GET", "/viewer", RouteId::kViewer},
    {"GET", "/viewer/{id}", RouteId::kViewer},
};

// Splits on '/'; an empty result means the path does not start with '/'. Empty segments
// (trailing or double slash) are kept: they match only a pattern's own empty segment.
std::vector<std::string_view> Split(std::string_view path) {
  std::vector<std::string_view> out;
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

// True when the decoded `path` segments fit `pattern`; the {id} segment goes to *param, the
// part of a "{k}<suffix>" segment before its (non-empty) suffix to *bin.
bool Matches(std::string_view pattern, const std::vector<std::string>& path, std::string* param,
             std::string* bin) {
  std::vector<std::string_view> want = Split(pattern);
  if (want.size() != path.size()) return false;
  for (std::size_t i = 0; i < want.size(); ++i) {
    if (path[i].empty() && !want[i].empty()) return false;  // only "/viewer/" has one
    if (want[i] == "{id}") {
      *param = path[i];
    } else if (want[i].substr(0, 3) == "{k}") {
      const std::string_view suffix = want[i].substr(3);
      const std::string_view segment = path[i];
      if (segment.size() <= suffix.size() ||
          segment.substr(segment.size() - suffix.size()) != suffix) {
        return false;
      }
      *bin = segment.substr(0, segment.size() - suffix.size());
    } else if (want[i] != path[i]) {
      return false;
    }
  }
  return true;
}

}  // namespace

// The methods RFC 9110 and RFC 5789 define, in RFC 9110's order.
constexpr std::string_view kKnownMethods[] = {"GET",     "HEAD",    "POST",  "PUT",  "DELETE",
                                              "CONNECT", "OPTIONS", "TRACE", "PATCH"};

const char* RouteTemplate(RouteId id) {
  for (const RouteSpec& r : kRoutes) {
    if (r.id == id) return r.pattern;
  }
  return "unmatched";
}

bool IsKnownMethod(std::string_view method) {
  return std::find(std::begin(kKnownMethods), std::end(kKnownMethods), method) !=
         std::end(kKnownMethods);
}

const std::string& ServedMethods() {
  // In the order RFC 9110 lists them; HEAD wherever GET is.
  static const std::string served = [] {
    std::string out;
    for (std::string_view m : kKnownMethods) {
      bool serves = false;
      for (const RouteSpec& r : kRoutes) {
        std::string_view want = r.method;
        serves = serves || want == m || (m == "HEAD" && want == "GET");
      }
      if (!serves) continue;
      if (!out.empty()) out += ", ";
      out += m;
    }
    return out;
  }();
  return served;
}

RouteMatch Route(std::string_view method, std::string_view path) {
  RouteMatch match;
  if (!IsKnownMethod(method)) {
    match.error_status = 501;
    return match;
  }
  std::vector<std::string> segments;
  for (std::string_view raw : Split(path)) {
    if (!PercentDecodeSegment(raw, &segments.emplace_back())) {
      match.error_status = 400;
      return match;
    }
  }
  for (const RouteSpec& r : kRoutes) {
    std::string param, bin;
    if (!Matches(r.pattern, segments, &param, &bin)) continue;
    if (match.label_route == RouteId::kNone) match.label_route = r.id;
    std::string_view want = r.method;
    if (method == want || (method == "HEAD" && want == "GET")) {
      match.id = r.id;
      match.label_route = r.id;
      match.job_id = std::move(param);
      match.bin = std::move(bin);
      match.allow.clear();
      return match;
    }
    if (!match.allow.empty()) match.allow += ", ";
    match.allow += want == "GET" ? "GET, HEAD" : r.method;
  }
  match.error_status = match.allow.empty() ? 404 : 405;
  return match;
}

}  // namespace jp::service
