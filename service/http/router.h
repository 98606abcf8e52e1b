// Maps (method, path) to a route: a pure function, no sockets. 400 (bad %-escape), 404, 405
// (+ Allow) and 501 (a method HTTP does not define) are decided here so every handler can assume
// its method and path shape. HEAD matches wherever GET does.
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
  kGetPackList,
  kHealthz,
  kReadyz,
  kMetrics,
  kOpenApi,
  kCreateSession,
  kGetSession,
  kDeleteSession,
  kSessionArrival,
  kCloseSessionBin,
  kCreateCell,
  kListCells,
  kGetCell,
  kCreateExecution,
  kGetExecution,
  kDeleteExecution,
  kCancelExecution,
  kExecutionTrajectory,
  kPostObservation,
  kGetBinPng,
  kGetBinSvg,
  kViewer,
  kDeleteCell,
};
inline constexpr int kRouteCount = 30;

// The route template used as the metrics/log label, e.g. "/v1/jobs/{id}"; "unmatched" for kNone.
const char* RouteTemplate(RouteId id);

struct RouteMatch {
  RouteId id = RouteId::kNone;
  int error_status = 0;  // 0 on a match, else 400, 404, 405 or 501
  std::string allow;     // for 405: the methods the path accepts, "GET, HEAD, DELETE"
  std::string job_id;    // the {id} path parameter (a job's or a session's), percent-decoded
  std::string bin;       // the {k} of ".../bins/{k}.png": the segment without its suffix
  // The route whose template labels this request in logs and metrics: the match, or for a 405
  // the first route with this path; kNone ("unmatched") for a 404.
  RouteId label_route = RouteId::kNone;
};

// `path` is the raw (still percent-encoded) path of the request target, without the query. It is
// split into segments first, then each is decoded, so "%2F" never makes a new segment.
RouteMatch Route(std::string_view method, std::string_view path);

// True for the methods RFC 9110 and RFC 5789 define (GET ... TRACE, PATCH): an unknown one is 501,
// a known one that the path does not allow is 405. Case-sensitive, as methods are.
bool IsKnownMethod(std::string_view method);

// The methods some route serves, from the route table ("GET, HEAD, POST, DELETE"; HEAD wherever
// GET is), for the 501 answer.
const std::string& ServedMethods();

}  // namespace jp::service
