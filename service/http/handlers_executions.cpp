#include "service/http/handlers_executions.h"

#include <algorithm>
#include <climits>
#include <memory>
#include <optional>
#include <set>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/cell_json.h"
#include "api/execute_plan.h"
#include "api/execution_json.h"
#include "api/json_fields.h"
#include "api/json_text.h"
#include "executor/cell/reference_cells.h"
#include "service/common/decimal.h"
#include "service/http/handlers_jobs.h"
#include "service/http/handlers_orders.h"
#include "service/http/http_job_json.h"
#include "service/http/json_body.h"
#include "service/http/problem.h"
#include "service/http/sha256.h"
#include "service/http/sse_events.h"
#include "service/worker/worker_monitor.h"

namespace jp::service {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

// The execute job `id`, or the problem to answer (404 for an unknown id or a pack job).
Result<Job> FindExecution(const HandlerContext& ctx, const std::string& id, HttpResponse* problem) {
  Result<Job> job = ctx.store->Get(id);
  if (!job.ok()) {
    *problem = job.status().code() == StatusCode::kNotFound ? NoExecutionProblem(id)
                                                            : StoreErrorProblem(job.status());
    return job.status();
  }
  if (job->kind != JobKind::kExecute) {
    *problem = NoExecutionProblem(id);
    return Status::NotFound("not an execution");
  }
  return job;
}

// The job object plus what the execution runs: plan job, cell, mode.
std::string ExecutionJsonText(const Job& job, bool with_result) {
  json o = JobObject(job);
  api::ValidationErrors errors;
  if (std::optional<api::ExecutionRequest> r =
          api::ParseExecutionRequest(job.order_json, &errors)) {
    o["plan_job"] = r->plan_job;
    o["cell"] = !r->cell_id.empty() ? json(r->cell_id) : json(r->cell_reference);
    o["mode"] = exec::ExecutionModeName(r->settings.mode);
  }
  std::string text = o.dump(-1, ' ', false, json::error_handler_t::replace);
  if (with_result && job.status == JobStatus::kSucceeded && !job.result_json.empty()) {
    text.pop_back();
    text += ",\"result\":" + job.result_json + "}";
  }
  return text;
}

HttpResponse ExecutionResponse(int status, const Job& job, bool with_result) {
  HttpResponse res = JsonResponse(status, ExecutionJsonText(job, with_result));
  res.SetHeader("ETag", JobEtag(job));
  if (!IsFinished(job.status)) res.SetHeader("Retry-After", "1");
  return res;
}

// The cell an execution names: a stored cell's id, a reference cell's name, or an inline
// document. Sets the request's cell fields, or answers the problem.
bool ResolveCell(const HandlerContext& ctx, const RequestCaller& caller, const json& cell,
                 api::ExecutionRequest* request, HttpResponse* problem) {
  api::ValidationErrors errors;
  if (cell.is_object()) {
    std::optional<exec::Cell> parsed = api::ParseCell(cell, &errors);
    if (!parsed) {
      for (api::FieldError& e : errors.errors) e.pointer = "/cell" + e.pointer;
      *problem = Problem(422, "validation", "the cell is invalid", errors.errors);
      return false;
    }
    request->cell = json::parse(api::CellToJson(*parsed).dump());
    return true;
  }
  if (!cell.is_string()) {
    *problem =
        InvalidField("/cell", "must be a cell id, a reference cell's name or a cell document");
    return false;
  }
  const std::string name = cell.get<std::string>();
  if (std::optional<exec::Cell> ref = exec::ReferenceCell(name)) {
    request->cell_reference = name;
    request->cell = json::parse(api::CellToJson(*ref).dump());
    return true;
  }
  Result<CellRecord> stored = ctx.cells->Get(name);
  // Another tenant's cell is answered as an unknown one (auth.h).
  if (stored.ok() && !caller.Sees(stored->owner)) stored = Status::NotFound("not the caller's");
  if (!stored.ok()) {
    if (stored.status().code() != StatusCode::kNotFound) {
      *problem = StoreErrorProblem(stored.status());
      return false;
    }
    std::string names;
    for (const std::string& n : exec::ReferenceCellNames()) names += ", " + n;
    *problem =
        InvalidField("/cell", "no cell '" + Echo(name) + "': give a cell id (POST /v1/cells)" +
                                  " or a reference cell" + names);
    return false;
  }
  request->cell_id = name;
  request->cell = json::parse(stored->cell_json, nullptr, false);
  return true;
}

}  // namespace

void HandleCreateExecution(const HandlerContext& ctx, const HttpRequest& request,
                           const std::string& plan_job_id, Reply reply) {
  HttpResponse problem;
  std::optional<json> body =
      ReadJsonObjectBody(request, kMaxExecutionBodyBytes, 16, false, &problem);
  if (!body) return reply(std::move(problem));
  std::string key;
  if (request.HasHeader("Idempotency-Key")) {
    key = std::string(request.Header("Idempotency-Key"));
    if (!IsValidIdempotencyKey(key)) {
      return reply(Problem(400, "bad-request",
                           "Idempotency-Key must be 1 to 255 printable ASCII characters",
                           {{"/headers/Idempotency-Key", "1 to 255 printable ASCII characters"}}));
    }
  }
  Result<Job> plan_job = ctx.store->Get(plan_job_id);
  if (!plan_job.ok()) {
    if (plan_job.status().code() == StatusCode::kNotFound) {
      return reply(NoJobProblem(plan_job_id));
    }
    return reply(StoreErrorProblem(plan_job.status()));
  }
  if (plan_job->kind != JobKind::kPack || plan_job->status != JobStatus::kSucceeded) {
    return reply(Problem(409, "no-plan",
                         "job '" + Echo(plan_job_id) + "' is " + JobKindName(plan_job->kind) +
                             ", " + JobStatusName(plan_job->status) +
                             ": only a succeeded pack job has a plan to execute"));
  }
  api::ValidationErrors errors;
  std::optional<api::ExecutionSettings> settings = api::ParseExecutionSettings(*body, &errors);
  if (!settings)
    return reply(Problem(422, "validation", "the execution is invalid", errors.errors));
  api::ExecutionRequest execution;
  execution.plan_job = plan_job_id;
  execution.settings = *settings;
  auto cell = body->find("cell");
  if (cell == body->end()) return reply(InvalidField("/cell", "is required"));
  if (!ResolveCell(ctx, request.caller, *cell, &execution, &problem)) {
    return reply(std::move(problem));
  }
  const json plan = json::parse(plan_job->result_json, nullptr, false);
  const std::int64_t placements = api::PlanPlacements(plan).value_or(0);
  if (placements > api::kMaxExecutionPlacements) {
    return reply(Problem(422, "validation",
                         "the plan places " + std::to_string(placements) +
                             " units; an execution takes at most " +
                             std::to_string(api::kMaxExecutionPlacements),
                         {{"", "the plan has too many placements for one execution"}}));
  }

  NewJob job;
  job.kind = JobKind::kExecute;
  job.order_json = api::ExecutionRequestToJson(execution);
  job.order_id = plan_job->order_id;
  job.idempotency_key = std::move(key);
  job.body_sha256 = Sha256Hex("execute " + plan_job_id + " " + request.body);
  job.total = placements;
  job.now_ms = ctx.env->NowMs();
  job.owner = request.caller.owner;
  Result<CreateResult> created = ctx.store->Create(job, ctx.config->max_queue);
  if (!created.ok()) return reply(CreateJobProblem(created.status()));
  if (created->created && ctx.workers) ctx.workers->Wake();
  const Job& made = created->job;
  HttpResponse res = ExecutionResponse(created->created || !IsFinished(made.status) ? 202 : 200,
                                       made, !created->created);
  res.SetHeader("Location", "/v1/executions/" + made.id);
  if (!created->created) res.SetHeader("Idempotency-Replayed", "true");
  reply(std::move(res));
}

HttpResponse HandleGetExecution(const HandlerContext& ctx, const HttpRequest& request,
                                const std::string& id) {
  HttpResponse problem;
  Result<Job> job = FindExecution(ctx, id, &problem);
  if (!job.ok()) return problem;
  const std::string etag = JobEtag(*job);
  if (std::optional<HttpResponse> not_modified = NotModified(request, etag)) return *not_modified;
  return ExecutionResponse(200, *job, true);
}

HttpResponse HandleDeleteExecution(const HandlerContext& ctx, const std::string& id) {
  HttpResponse problem;
  if (!FindExecution(ctx, id, &problem).ok()) return problem;
  HttpResponse res = HandleDeleteJob(ctx, id);
  if (res.status == 204) (void)ctx.cells->DeleteObservations(id);  // tiny rows; best effort
  return res;
}

HttpResponse HandleCancelExecution(const HandlerContext& ctx, const std::string& id) {
  HttpResponse problem;
  if (!FindExecution(ctx, id, &problem).ok()) return problem;
  Result<Job> job = ctx.store->RequestCancel(id, ctx.env->NowMs());
  if (!job.ok()) {
    if (job.status().code() == StatusCode::kFailedPrecondition) {
      return Problem(409, "not-cancelable", "execution '" + Echo(id) + "' has already finished");
    }
    return job.status().code() == StatusCode::kNotFound ? NoExecutionProblem(id)
                                                        : StoreErrorProblem(job.status());
  }
  return ExecutionResponse(IsFinished(job->status) ? 200 : 202, *job, false);
}

namespace {

// The observation itself, without an Idempotency-Key.
HttpResponse PostObservation(const HandlerContext& ctx, const HttpRequest& request,
                             const std::string& id) {
  HttpResponse problem;
  std::optional<json> body =
      ReadJsonObjectBody(request, kMaxObservationBodyBytes, 16, false, &problem);
  if (!body) return problem;
  api::ValidationErrors errors;
  api::FieldReader r(&errors, 20);
  ObservationKey key{id, 0, 0, 0};
  const std::string range =
      "must be an integer in [0, " + std::to_string(kMaxObservationIndex) + "]";
  for (auto [name, into, required] :
       {std::tuple{"bin", &key.bin, false}, std::tuple{"step", &key.step, true},
        std::tuple{"attempt", &key.attempt, true}}) {
    const std::string pointer = std::string("/") + name;
    if (const json* v = r.Member(*body, name, pointer, required)) {
      if (auto n = r.Integer(*v, pointer, 0, kMaxObservationIndex, range)) *into = *n;
    }
  }
  std::string pose_json;
  if (const json* pose = r.Member(*body, "pose", "/pose", true)) {
    if (pose->is_null()) {
      pose_json = "null";  // the box was not seen: a manual intervention
    } else {
      api::ValidationErrors pose_errors;
      std::optional<exec::BoxPose> parsed = api::ParseBoxPose(*pose, "/pose", &pose_errors);
      for (const api::FieldError& e : pose_errors.errors) r.Fail(e.pointer, e.message);
      if (parsed) pose_json = api::BoxPoseToJson(*parsed).dump();
    }
  }
  r.Finish();
  if (r.failed()) return Problem(422, "validation", "the observation is invalid", errors.errors);

  Result<Job> job = FindExecution(ctx, id, &problem);
  if (!job.ok()) return problem;
  std::optional<api::ExecutionRequest> execution =
      api::ParseExecutionRequest(job->order_json, &errors);
  if (!execution) return Problem(500, "internal", "stored execution unreadable");
  if (execution->settings.mode != exec::ExecutionMode::kLive) {
    return Problem(409, "not-live",
                   "execution '" + Echo(id) + "' is a simulation: it observes its own placements");
  }
  auto not_awaited = [&](const std::string& why) {
    std::string detail = "bin " + std::to_string(key.bin) + " step " + std::to_string(key.step) +
                         " attempt " + std::to_string(key.attempt) + " is not awaited: " + why;
    return Problem(409, "not-awaited", detail);
  };
  if (job->status != JobStatus::kRunning) {
    return not_awaited(std::string("the execution is ") + JobStatusName(job->status));
  }
  Result<ObservationPosted> posted = ctx.cells->Post(key, pose_json, ctx.env->NowMs());
  if (!posted.ok()) {
    if (posted.status().code() == StatusCode::kFailedPrecondition) {
      Result<std::optional<ObservationKey>> pending = ctx.cells->Pending(id);
      if (pending.ok() && pending->has_value()) {
        const ObservationKey& p = **pending;
        return not_awaited("the execution awaits bin " + std::to_string(p.bin) + " step " +
                           std::to_string(p.step) + " attempt " + std::to_string(p.attempt));
      }
      return not_awaited("the execution awaits no observation now");
    }
    if (posted.status().code() == StatusCode::kAlreadyExists) {
      return Problem(409, "observation-conflict",
                     "another pose was already received for this placement attempt");
    }
    return StoreErrorProblem(posted.status());
  }
  const bool replayed = *posted == ObservationPosted::kReplayed;
  ordered_json answer = {{"execution", id},
                         {"bin", key.bin},
                         {"step", key.step},
                         {"attempt", key.attempt},
                         {"pose", ordered_json::parse(pose_json)}};
  HttpResponse res = JsonResponse(replayed ? 200 : 202, answer.dump());
  if (replayed) res.SetHeader("Idempotency-Replayed", "true");
  return res;
}

// The first answer given under a key, to a request with body digest `digest`.
HttpResponse ReplayedAnswer(const ObservationAnswer& first, const std::string& digest) {
  if (first.body_sha256 != digest) {
    return Problem(422, "idempotency-key-reuse",
                   "this Idempotency-Key was used with a different body");
  }
  HttpResponse res = JsonResponse(first.status, first.body);
  res.SetHeader("Idempotency-Replayed", "true");
  return res;
}

}  // namespace

// With an Idempotency-Key, the first 2xx answer is kept (durably, per execution) and given again
// to every request with that key and the same body, whatever the execution does meanwhile;
// another body is 422. Problems are not kept: a retry after a 409 or a 503 is tried afresh.
HttpResponse HandlePostObservation(const HandlerContext& ctx, const HttpRequest& request,
                                   const std::string& id) {
  if (!request.HasHeader("Idempotency-Key")) return PostObservation(ctx, request, id);
  const std::string key(request.Header("Idempotency-Key"));
  if (!IsValidIdempotencyKey(key)) {
    return Problem(400, "bad-request",
                   "Idempotency-Key must be 1 to 255 printable ASCII characters",
                   {{"/headers/Idempotency-Key", "1 to 255 printable ASCII characters"}});
  }
  const std::string digest = Sha256Hex(request.body);
  Result<std::optional<ObservationAnswer>> kept = ctx.cells->KeptObservationAnswer(id, key);
  if (!kept.ok()) return StoreErrorProblem(kept.status());
  if (kept->has_value()) return ReplayedAnswer(**kept, digest);
  HttpResponse res = PostObservation(ctx, request, id);
  if (res.status / 100 != 2) return res;
  Result<ObservationAnswer> first =
      ctx.cells->KeepObservationAnswer(id, key, {digest, res.status, res.body}, ctx.env->NowMs());
  // The pose is recorded already; a retry then gets the store's own replay (200).
  if (!first.ok()) return res;
  if (first->body_sha256 != digest || first->body != res.body) {
    return ReplayedAnswer(*first, digest);  // a concurrent request with this key came first
  }
  return res;
}

std::string TrajectoryLine(const JobEvent& event) {
  std::string head =
      "{\"seq\":" + std::to_string(event.seq) + ",\"type\":" + json(event.type).dump();
  if (event.payload.size() < 2 || event.payload.front() != '{') return head + "}";
  if (event.payload == "{}") return head + "}";
  return head + "," + event.payload.substr(1);
}

namespace {

// Events read from the store per page (StreamEventLog bounds one write at 256 KiB too): a
// segment with samples at the controller rate is large, so fewer per page.
constexpr int kTrajectoryPage = 64;
constexpr int kSamplesPage = 8;

// One trajectory event as an NDJSON line or an SSE event, a segment with its samples when asked.
struct TrajectoryFormat {
  bool sse = false;
  bool samples = false;
  double rate_hz = 250;

  std::string operator()(const JobEvent& e) const {
    std::string line;
    if (samples && e.type == "segment") {
      json payload = json::parse(e.payload, nullptr, false);
      std::optional<exec::Segment> segment;
      if (payload.is_object() && payload.contains("segment")) {
        segment = api::ParseSegmentJson(payload["segment"]);
      }
      if (segment) {
        ordered_json out = ordered_json::parse(e.payload);
        out["segment"] = api::SegmentWithSamples(*segment, rate_hz);
        line = TrajectoryLine({e.seq, e.type, out.dump(), e.at_ms});
      }
    }
    if (line.empty()) line = TrajectoryLine(e);
    if (!sse) return line + "\n";
    return "id: " + std::to_string(e.seq) + "\nevent: " + e.type + "\ndata: " + line + "\n\n";
  }
};

}  // namespace

void HandleExecutionTrajectory(const HandlerContext& ctx, const HttpRequest& request,
                               const std::string& id, Reply reply) {
  std::vector<std::pair<std::string, std::string>> params;
  if (!ParseQuery(request.query, &params)) {
    return reply(
        Problem(400, "bad-request", "malformed query string", {{"/query", "bad % escape"}}));
  }
  std::int64_t after = 0;
  bool samples = false;
  std::vector<api::FieldError> errors;
  std::set<std::string> seen;
  for (const auto& [key, value] : params) {
    const std::string pointer = "/query/" + key;
    if (key != "after" && key != "samples") continue;
    if (!seen.insert(key).second) {
      errors.push_back({pointer, "given more than once"});
    } else if (key == "after") {
      std::optional<std::int64_t> v =
          value.size() <= 18 ? ParseDecimal(value, 0, INT64_MAX) : std::nullopt;
      if (v) after = *v;
      else errors.push_back({pointer, "must be a non-negative integer (an event seq)"});
    } else if (value == "true" || value == "false") {
      samples = value == "true";
    } else {
      errors.push_back({pointer, "must be true or false"});
    }
  }
  if (!errors.empty())
    return reply(Problem(400, "bad-request", "invalid query parameters", errors));
  HttpResponse problem;
  Result<Job> job = FindExecution(ctx, id, &problem);
  if (!job.ok()) return reply(std::move(problem));

  TrajectoryFormat format;
  format.samples = samples;
  const std::string_view accept = request.Header("Accept");
  format.sse = accept.find("text/event-stream") != std::string_view::npos;
  EventLogStream stream;
  stream.job_id = id;
  stream.after_seq = after;
  if (request.HasHeader("Last-Event-ID")) {
    if (std::optional<std::int64_t> last = ParseLastEventId(request.Header("Last-Event-ID"))) {
      stream.after_seq = *last;
    }
  }
  api::ValidationErrors unused;
  if (std::optional<api::ExecutionRequest> r =
          api::ParseExecutionRequest(job->order_json, &unused)) {
    if (r->cell.is_object() && r->cell.contains("rate_hz") && r->cell["rate_hz"].is_number()) {
      format.rate_hz = r->cell["rate_hz"].get<double>();
    }
  }
  stream.page = samples ? kSamplesPage : kTrajectoryPage;
  stream.keepalive = format.sse ? std::string(kSseKeepalive) : std::string("\n");
  stream.format = format;
  // The job's state is read before each page: a job finished before that read has all its
  // events in the log.
  auto finished = std::make_shared<bool>(false);
  stream.before_read = [&ctx, id, finished] {
    Result<Job> now = ctx.store->Get(id);
    if (!now.ok()) return false;  // deleted meanwhile, or the store failed
    *finished = IsFinished(now->status);
    return true;
  };
  stream.finished = [finished] { return *finished; };
  HttpResponse res;
  res.status = 200;
  res.content_type = format.sse ? "text/event-stream" : "application/x-ndjson";
  res.SetHeader("Cache-Control", "no-cache");
  res.stream = [&ctx, stream = std::move(stream)](std::shared_ptr<EventSink> sink) {
    StreamEventLog(ctx, stream, std::move(sink));
  };
  reply(std::move(res));
}

}  // namespace jp::service
