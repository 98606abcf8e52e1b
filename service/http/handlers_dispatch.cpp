#include "service/http/handlers_dispatch.h"

#include "service/http/auth.h"
#include "service/http/handlers_cells.h"
#include "service/http/handlers_executions.h"
#include "service/http/handlers_jobs.h"
#include "service/http/handlers_ops.h"
#include "service/http/handlers_orders.h"
#include "service/http/handlers_render.h"
#include "service/http/handlers_sessions.h"
#include "service/http/handlers_viewer.h"
#include "service/http/problem.h"
#include "service/http/sse_events.h"

namespace jp::service {

HttpResponse StoreErrorProblem(const Status& status) {
  if (status.code() == StatusCode::kUnavailable) {
    // Busy, locked or a full disk: worth retrying (with the same Idempotency-Key) shortly.
    HttpResponse res = Problem(503, "unavailable", status.message());
    res.SetHeader("Retry-After", "1");
    return res;
  }
  return Problem(500, "internal", status.message());
}

HttpResponse CreateJobProblem(const Status& status) {
  switch (status.code()) {
    case StatusCode::kAlreadyExists:
      return Problem(422, "idempotency-key-reuse",
                     "this Idempotency-Key was used with a different body");
    case StatusCode::kResourceExhausted: {
      HttpResponse res = Problem(503, "queue-full", status.message());
      res.SetHeader("Retry-After", "1");
      return res;
    }
    default: return StoreErrorProblem(status);
  }
}

HttpResponse NoJobProblem(const std::string& id) {
  return Problem(404, "not-found", "no job with id '" + Echo(id) + "'");
}

HttpResponse NoExecutionProblem(const std::string& id) {
  return Problem(404, "not-found", "no execution with id '" + Echo(id) + "'");
}

HttpResponse NoSessionProblem(const std::string& id) {
  return Problem(404, "not-found", "no session " + Echo(id));
}

HttpResponse NoCellProblem(const std::string& id) {
  return Problem(404, "not-found", "no cell with id '" + Echo(id) + "'");
}

HttpResponse JsonResponse(int status, std::string body) {
  HttpResponse res;
  res.status = status;
  res.content_type = "application/json";
  res.body = std::move(body);
  return res;
}

void HandleRoute(const HandlerContext& ctx, HttpRequest& request, const RouteMatch& match,
                 Reply reply) {
  if (std::optional<HttpResponse> refused = Authorize(ctx, request, match)) {
    return reply(std::move(*refused));
  }
  switch (match.id) {
    case RouteId::kCreateOrder: return HandleCreateOrder(ctx, request, std::move(reply));
    case RouteId::kListJobs: return reply(HandleListJobs(ctx, request));
    case RouteId::kGetJob: return reply(HandleGetJob(ctx, request, match.job_id));
    case RouteId::kDeleteJob: return reply(HandleDeleteJob(ctx, match.job_id));
    case RouteId::kCancelJob: return reply(HandleCancelJob(ctx, match.job_id));
    case RouteId::kJobEvents: return HandleJobEvents(ctx, request, match.job_id, std::move(reply));
    case RouteId::kGetPackList: return reply(HandleGetPackList(ctx, match.job_id));
    case RouteId::kHealthz: return reply(HandleHealthz());
    case RouteId::kReadyz: return reply(HandleReadyz(ctx));
    case RouteId::kMetrics: return reply(HandleMetrics(ctx));
    case RouteId::kOpenApi: return reply(HandleOpenApi());
    case RouteId::kCreateSession: return reply(HandleCreateSession(ctx, request));
    case RouteId::kGetSession: return reply(HandleGetSession(ctx, match.job_id));
    case RouteId::kDeleteSession: return reply(HandleDeleteSession(ctx, match.job_id));
    case RouteId::kSessionArrival: {
      // A decision takes up to its budget: on the decision pool, with its own copy of the
      // request (the caller's may not outlive this call).
      StorePool* decisions = ctx.decisions ? ctx.decisions : ctx.pool;
      decisions->Post([&ctx, request, id = match.job_id, reply = std::move(reply)] {
        reply(HandleSessionArrival(ctx, request, id));
      });
      return;
    }
    case RouteId::kCloseSessionBin: return reply(HandleCloseSessionBin(ctx, request, match.job_id));
    case RouteId::kCreateCell: return reply(HandleCreateCell(ctx, request));
    case RouteId::kListCells: return reply(HandleListCells(ctx, request));
    case RouteId::kGetCell: return reply(HandleGetCell(ctx, match.job_id));
    case RouteId::kDeleteCell: return reply(HandleDeleteCell(ctx, match.job_id));
    case RouteId::kCreateExecution:
      return HandleCreateExecution(ctx, request, match.job_id, std::move(reply));
    case RouteId::kGetExecution: return reply(HandleGetExecution(ctx, request, match.job_id));
    case RouteId::kDeleteExecution: return reply(HandleDeleteExecution(ctx, match.job_id));
    case RouteId::kCancelExecution: return reply(HandleCancelExecution(ctx, match.job_id));
    case RouteId::kExecutionTrajectory:
      return HandleExecutionTrajectory(ctx, request, match.job_id, std::move(reply));
    case RouteId::kPostObservation: return reply(HandlePostObservation(ctx, request, match.job_id));
    case RouteId::kGetBinPng:
    case RouteId::kGetBinSvg: return reply(HandleGetBinPicture(ctx, request, match));
    case RouteId::kViewer: return reply(HandleViewer(request, match.job_id));
    case RouteId::kNone: break;
  }
  reply(Problem(404, "not-found", "no such route"));
}

}  // namespace jp::service
