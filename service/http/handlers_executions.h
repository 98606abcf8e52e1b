// Robot executions (README "Robot executor"): POST /v1/jobs/{plan_job_id}/executions queues a job
// of kind execute for a succeeded pack job's plan on a cell; GET/DELETE /v1/executions/{id} and
// POST .../cancel are the job routes for it (the execution object is the job object plus
// "plan_job", "cell" and "mode", with the summary as "result"); GET .../trajectory streams its
// event log as NDJSON (or SSE); POST .../observations is a live cell's report of where a box
// landed.
#pragma once

#include <string>

#include "service/http/handlers_context.h"

namespace jp::service {

// Documented bounds (README "Limits", openapi.yaml).
inline constexpr std::size_t kMaxExecutionBodyBytes = 64 * 1024;  // inline cell documents fit
inline constexpr std::size_t kMaxObservationBodyBytes = 4 * 1024;
inline constexpr std::int64_t kMaxObservationIndex = 1'000'000;  // bin, step, attempt

void HandleCreateExecution(const HandlerContext& ctx, const HttpRequest& request,
                           const std::string& plan_job_id, Reply reply);
HttpResponse HandleGetExecution(const HandlerContext& ctx, const HttpRequest& request,
                                const std::string& id);
HttpResponse HandleDeleteExecution(const HandlerContext& ctx, const std::string& id);
HttpResponse HandleCancelExecution(const HandlerContext& ctx, const std::string& id);
HttpResponse HandlePostObservation(const HandlerContext& ctx, const HttpRequest& request,
                                   const std::string& id);
// NDJSON (application/x-ndjson) or, on Accept: text/event-stream, SSE; from ?after=SEQ (or
// Last-Event-ID), with ?samples=true expanding segments at the controller rate.
void HandleExecutionTrajectory(const HandlerContext& ctx, const HttpRequest& request,
                               const std::string& id, Reply reply);

// One stored event as a trajectory line: {"seq": N, "type": T, ...its payload}.
std::string TrajectoryLine(const JobEvent& event);

}  // namespace jp::service
