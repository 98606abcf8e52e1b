#include "service/worker/execution_runner.h"

#include <cmath>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/cell_json.h"
#include "api/execute_plan.h"
#include "api/execution_json.h"
#include "api/json_fields.h"

namespace jp::service {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

using Clock = std::chrono::steady_clock;

std::string Compact(const ordered_json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

// The job's event log as the executor's sink: events buffered and appended a batch at a time
// (one durable transaction), the "done" event held back until the summary can go with it.
class LogSink final : public exec::ExecutionSink {
 public:
  explicit LogSink(ExecutionRunContext& ctx) : ctx_(ctx) {}

  void SetInstance(const Instance& instance) { instance_ = instance; }

  Status Emit(const exec::ExecutionEvent& event) override {
    if (event.type == exec::EventType::kPlaced) ++placed_;
    ordered_json line = api::ExecutionEventToJson(event, instance_ ? &*instance_ : nullptr);
    if (event.type == exec::EventType::kDone) {
      done_ = std::move(line);
      return Status::Ok();
    }
    return Add(exec::EventTypeName(event.type), std::move(line));
  }

  // A service event (not the executor's): restart, observation_awaited.
  Status Add(const std::string& type, ordered_json line) {
    line.erase("type");  // the log's own column
    pending_.push_back({type, Compact(line)});
    if (pending_.size() >= kExecutionEventBatch ||
        Clock::now() - last_flush_ >= ctx_.flush_interval) {
      return Flush();
    }
    return Status::Ok();
  }

  Status Flush() {
    last_flush_ = Clock::now();
    if (!pending_.empty()) {
      Result<std::int64_t> appended =
          ctx_.jobs->AppendEvents(ctx_.job.id, ctx_.worker, pending_, ctx_.env->NowMs());
      pending_.clear();
      if (!appended.ok()) return appended.status();
    }
    // Between events: the place to notice a cancel.
    if (!ctx_.heartbeat(placed_, false)) {
      ctx_.canceled = true;
      return Status::Cancelled("canceled");
    }
    return Status::Ok();
  }

  // The held "done" line with the summary, then everything still buffered.
  Status Finish(const ordered_json& summary) {
    ordered_json done = done_.value_or(ordered_json{{"type", "done"}});
    done["summary"] = summary;
    done.erase("type");
    pending_.push_back({"done", Compact(done)});
    return Flush();
  }

  std::int64_t placed() const { return placed_; }

 private:
  ExecutionRunContext& ctx_;
  std::optional<Instance> instance_;
  std::vector<JobStore::NewEvent> pending_;
  Clock::time_point last_flush_ = Clock::now();
  std::optional<ordered_json> done_;
  std::int64_t placed_ = 0;
};

// Live mode: the cell reports where each box landed (POST /v1/executions/{id}/observations).
class LiveObserver final : public exec::PlacementObserver {
 public:
  LiveObserver(ExecutionRunContext& ctx, LogSink& sink, double timeout_s)
      : ctx_(ctx), sink_(sink), timeout_s_(timeout_s) {}

  Result<exec::BoxPose> Observe(const exec::AttemptContext& at) override {
    const ObservationKey key{ctx_.job.id, at.bin, at.step, at.attempt};
    if (Status s = ctx_.cells->Await(key, ctx_.env->NowMs()); !s.ok()) return s;
    // The cell learns what to report from the stream: the events so far, then this one.
    ordered_json line = {{"bin", at.bin},
                         {"step", at.step},
                         {"attempt", at.attempt},
                         {"commanded", api::BoxPoseToJson(at.commanded.pose)},
                         {"timeout_s", ordered_json(api::JsonNumber(timeout_s_))}};
    if (Status s = sink_.Add("observation_awaited", std::move(line)); !s.ok()) return s;
    if (Status s = sink_.Flush(); !s.ok()) return s;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(timeout_s_));
    Result<std::string> pose =
        ctx_.cells->WaitObservation(key, deadline, ctx_.observation_poll, [&] {
          if (ctx_.heartbeat(sink_.placed(), false)) return false;
          ctx_.canceled = true;
          return true;
        });
    if (!pose.ok()) {
      if (pose.status().code() == StatusCode::kDeadlineExceeded) {
        return Status::DeadlineExceeded(
            "no observation for bin " + std::to_string(at.bin) + " step " +
            std::to_string(at.step) + " attempt " + std::to_string(at.attempt) + " within " +
            api::FormatNumber(timeout_s_) + " s: the cell needs a manual intervention");
      }
      return pose.status();
    }
    const json doc = json::parse(*pose, nullptr, false);
    if (doc.is_null()) return Status::NotFound("the cell did not see the box");
    api::ValidationErrors errors;
    std::optional<exec::BoxPose> parsed = api::ParseBoxPose(doc, "/pose", &errors);
    if (!parsed) return Status::Internal("stored observation unreadable: " + errors.Summary());
    return *parsed;
  }

 private:
  ExecutionRunContext& ctx_;
  LogSink& sink_;
  double timeout_s_;
};

// True when the log already holds events of an earlier run of this job (a restart).
Result<bool> RanBefore(ExecutionRunContext& ctx) {
  Result<std::vector<JobEvent>> first = ctx.jobs->ReadEvents(ctx.job.id, 0, 64);
  if (!first.ok()) return first.status();
  for (const JobEvent& e : *first) {
    if (e.type != "status") return true;
  }
  return false;
}

}  // namespace

Result<std::string> RunExecution(ExecutionRunContext& ctx) {
  api::ValidationErrors errors;
  std::optional<api::ExecutionRequest> request =
      api::ParseExecutionRequest(ctx.job.order_json, &errors);
  if (!request) return Status::Internal("stored execution unreadable: " + errors.Summary());
  std::optional<exec::Cell> cell = api::ParseCell(request->cell, &errors);
  if (!cell) return Status::Internal("stored cell unreadable: " + errors.Summary());

  Result<Job> plan_job = ctx.jobs->Get(request->plan_job);
  if (!plan_job.ok()) {
    if (plan_job.status().code() == StatusCode::kNotFound) {
      return Status::FailedPrecondition("plan job " + request->plan_job + " no longer exists");
    }
    return plan_job.status();
  }
  if (plan_job->kind != JobKind::kPack || plan_job->status != JobStatus::kSucceeded) {
    return Status::FailedPrecondition("job " + request->plan_job + " is not a succeeded pack job");
  }

  exec::Offset initial;
  if (!request->cell_id.empty()) {
    Result<CellRecord> stored = ctx.cells ? ctx.cells->Get(request->cell_id)
                                          : Result<CellRecord>(Status::Internal("no cell store"));
    if (!stored.ok()) return stored.status();
    initial = {stored->offset.x, stored->offset.y, stored->offset.z, stored->offset.yaw};
  }

  LogSink sink(ctx);
  Result<bool> restarted = RanBefore(ctx);
  if (!restarted.ok()) return restarted.status();
  const bool live = request->settings.mode == exec::ExecutionMode::kLive;
  if (*restarted) {
    if (live) {
      return Status::FailedPrecondition(
          "a live execution does not restart: its worker stopped at an unknown point of the "
          "cell's work; check the cell and post a new execution");
    }
    Status s = sink.Add("restart", {{"message",
                                     "the execution restarted after its worker stopped; the "
                                     "events before this one are superseded"}});
    if (!s.ok()) return s;
  }

  std::unique_ptr<exec::MotionPlanner> motion;
  if (ctx.motion) motion = ctx.motion(request->settings.seed);
  std::unique_ptr<LiveObserver> observer;
  if (live) {
    if (!ctx.cells) return Status::Internal("a live execution needs the cell store");
    observer = std::make_unique<LiveObserver>(ctx, sink, request->settings.observation_timeout_s);
  }

  api::ExecutePlanInput input;
  input.order_text = plan_job->order_json;
  input.plan_text = plan_job->result_json;
  input.cell = *cell;
  input.settings = request->settings;
  input.initial_offset = initial;
  Result<api::ExecutePlanResult> result =
      api::ExecutePlan(input, motion.get(), observer.get(), sink, &errors,
                       [&](const Instance& instance) { sink.SetInstance(instance); });
  if (!result.ok()) {
    Status flushed = sink.Flush();  // what happened before the failure stays in the log
    if (!result.status().ok() && ctx.canceled) return Status::Cancelled("canceled");
    (void)flushed;
    return result.status();
  }
  if (Status s = sink.Finish(result->summary_json); !s.ok()) return s;
  if (!request->cell_id.empty()) {
    const exec::Offset& o = result->summary.final_offset;
    Status s =
        ctx.cells->SetOffset(request->cell_id, {o.x, o.y, o.z, o.yaw, 0, 0}, ctx.env->NowMs());
    if (!s.ok()) return s;
  }
  (void)ctx.heartbeat(sink.placed(), true);
  return Compact(result->summary_json);
}

}  // namespace jp::service
