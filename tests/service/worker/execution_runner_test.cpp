// RunExecution against the in-memory stores: a succeeded pack job's plan executed on a reference
// cell (a straight-line motion double; the executor's FRM loop and, in simulate mode, its
// simulated cell are the real ones), live mode with observations posted by a "cell" thread, the
// observation deadline, restarts, cancellation and the plan job's preconditions.
#include "service/worker/execution_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/cell_json.h"
#include "api/execute_plan.h"
#include "api/pack_order.h"
#include "executor/cell/reference_cells.h"
#include "service/store/memory_cell_store.h"
#include "service/store/memory_job_store.h"

namespace jp::service {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

constexpr std::int64_t kT0 = 1'700'000'000'000;

const std::string kOrder = R"({"order_id": "PAL-1", "bin": {"size": [1200, 800, 1000]},
  "items": [{"sku": "CARTON", "size": [400, 300, 200], "quantity": 4}],
  "options": {"buffer": 0.1}})";

// One straight joint edge per move.
struct StraightMotion : exec::MotionPlanner {
  Result<exec::MovePlan> PlanMove(const exec::Cell& cell, const exec::Scene&,
                                  const exec::MoveRequest& r) override {
    exec::MovePlan plan;
    exec::Joints end = r.start;
    end[0] += 0.01;
    plan.segments.push_back(exec::TimeParameterise(exec::Stage::kTransfer, cell.limits,
                                                   {r.start, end}, r.start_time, true));
    plan.end = end;
    return plan;
  }
};

bool WaitFor(const std::function<bool()>& pred, std::chrono::milliseconds timeout = 30s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return pred();
}

class ExecutionRunnerTest : public ::testing::Test {
 protected:
  // A succeeded pack job with kOrder's plan.
  std::string PlanJob() {
    NewJob j;
    j.order_json = kOrder;
    j.total = 4;
    j.now_ms = kT0;
    Result<CreateResult> made = jobs_.Create(j, 0);
    EXPECT_TRUE(made.ok());
    Result<std::optional<Job>> claimed = jobs_.ClaimNext("wp", 10'000, kT0);
    EXPECT_TRUE(claimed.ok() && claimed->has_value());
    Result<std::string> plan = api::PackOrder(kOrder, {});
    EXPECT_TRUE(plan.ok());
    EXPECT_TRUE(jobs_.Finish(made->job.id, "wp", JobStatus::kSucceeded, *plan, "", kT0).ok());
    return made->job.id;
  }

  // An execute job for `plan_job`, claimed by "we"; the cell is stored when `stored`.
  Job ExecuteJob(const std::string& plan_job, const std::string& mode, bool stored = true,
                 const json& options = json::object()) {
    exec::Cell cell = exec::KukaKr120R2500Pro();
    api::ExecutionRequest r;
    r.plan_job = plan_job;
    r.cell = json::parse(api::CellToJson(cell).dump());
    if (stored) r.cell_id = cells_.Create(r.cell.dump(), kT0)->id;
    else r.cell_reference = "kr120r2500pro";
    api::ValidationErrors errors;
    r.settings = *api::ParseExecutionSettings({{"mode", mode}, {"options", options}}, &errors);
    NewJob j;
    j.kind = JobKind::kExecute;
    j.order_json = api::ExecutionRequestToJson(r);
    j.total = 4;
    j.now_ms = kT0;
    EXPECT_TRUE(jobs_.Create(j, 0).ok());
    Result<std::optional<Job>> claimed = jobs_.ClaimNext("we", 10'000, kT0);
    EXPECT_TRUE(claimed.ok() && claimed->has_value());
    cell_id_ = r.cell_id;
    return claimed->value_or(Job{});
  }

  ExecutionRunContext Context(const Job& job) {
    ExecutionRunContext ctx;
    ctx.jobs = &jobs_;
    ctx.cells = &cells_;
    ctx.job = job;
    ctx.worker = "we";
    ctx.flush_interval = 0ms;
    ctx.observation_poll = 5ms;
    ctx.heartbeat = [this, id = job.id](std::int64_t placed, bool) {
      ++beats_;
      Result<Job> beat = jobs_.Heartbeat(id, "we", placed, 4, 10'000, kT0);
      return beat.ok() && !beat->cancel_requested;
    };
    ctx.motion = [](std::uint64_t) { return std::make_unique<StraightMotion>(); };
    return ctx;
  }

  std::vector<JobEvent> Events(const std::string& id) {
    std::vector<JobEvent> all;
    for (;;) {
      Result<std::vector<JobEvent>> page =
          jobs_.ReadEvents(id, all.empty() ? 0 : all.back().seq, kMaxEventPage);
      if (!page.ok() || page->empty()) return all;
      all.insert(all.end(), page->begin(), page->end());
    }
  }
  int Count(const std::vector<JobEvent>& events, const std::string& type) {
    return static_cast<int>(std::count_if(events.begin(), events.end(),
                                          [&](const JobEvent& e) { return e.type == type; }));
  }

  MemoryJobStore jobs_;
  MemoryCellStore cells_;
  std::string cell_id_;
  int beats_ = 0;
};

TEST_F(ExecutionRunnerTest, SimulatesThePlanLogsItsEventsAndStoresTheOffset) {
  const Job job = ExecuteJob(PlanJob(), "simulate");
  ExecutionRunContext ctx = Context(job);
  Result<std::string> summary = RunExecution(ctx);
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  const json s = json::parse(*summary);
  EXPECT_EQ(s["placements"], 4);
  const std::vector<JobEvent> events = Events(job.id);
  for (const char* type : {"bin", "segment", "attempt", "sensed", "fault_score", "placed"}) {
    EXPECT_GT(Count(events, type), 0) << type;
  }
  EXPECT_EQ(Count(events, "placed"), 4);
  EXPECT_EQ(Count(events, "warning"), 0);  // the order reserved a buffer
  ASSERT_EQ(events.back().type, "done");
  const json done = json::parse(events.back().payload);
  EXPECT_EQ(done["summary"], s);
  const json placed = json::parse(std::find_if(events.begin(), events.end(), [](auto& e) {
                                    return e.type == "placed";
                                  })->payload);
  EXPECT_EQ(placed["sku"], "CARTON");
  EXPECT_FALSE(placed.contains("type"));  // the log's own column
  Result<CellRecord> cell = cells_.Get(cell_id_);
  EXPECT_EQ(cell->offset.executions, 1);
  EXPECT_NEAR(cell->offset.x, s["final_offset"]["x"].get<double>(), 1e-6);  // JSON: micrometres
  EXPECT_EQ(jobs_.Get(job.id)->placed, 4);
}

TEST_F(ExecutionRunnerTest, LiveWaitsForTheCellsObservations) {
  const Job job = ExecuteJob(PlanJob(), "live", false);
  int posted = 0;
  std::atomic<bool> done{false};
  // The cell: reads what is awaited from the stream, reports the box where it was commanded.
  std::thread cell([&] {
    std::int64_t after = 0;
    while (!done) {
      Result<std::vector<JobEvent>> page = jobs_.ReadEvents(job.id, after, 100);
      if (!page.ok()) break;
      for (const JobEvent& e : *page) {
        after = e.seq;
        if (e.type != "observation_awaited") continue;
        const json a = json::parse(e.payload);
        ObservationKey key{job.id, a["bin"].get<std::int64_t>(), a["step"].get<std::int64_t>(),
                           a["attempt"].get<std::int64_t>()};
        EXPECT_TRUE(cells_.Post(key, a["commanded"].dump(), kT0).ok());
        ++posted;
      }
      std::this_thread::sleep_for(1ms);
    }
  });
  ExecutionRunContext ctx = Context(job);
  Result<std::string> summary = RunExecution(ctx);
  done = true;
  cell.join();
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  const json s = json::parse(*summary);
  EXPECT_EQ(s["placements"], 4);
  EXPECT_EQ(s["rectifications"], 0);  // every box exactly where it was commanded
  EXPECT_EQ(posted, 4);
  EXPECT_EQ(Count(Events(job.id), "observation_awaited"), 4);
}

TEST_F(ExecutionRunnerTest, ALiveObservationThatNeverComesFailsTheRun) {
  const Job job = ExecuteJob(PlanJob(), "live", true, {{"observation_timeout_s", 0.02}});
  ExecutionRunContext ctx = Context(job);
  Result<std::string> summary = RunExecution(ctx);
  EXPECT_EQ(summary.status().code(), StatusCode::kDeadlineExceeded);
  EXPECT_NE(summary.status().message().find("manual intervention"), std::string::npos);
  const std::vector<JobEvent> events = Events(job.id);
  EXPECT_EQ(Count(events, "observation_awaited"), 1);
  EXPECT_GT(Count(events, "segment"), 0);  // what ran before the wait is in the log
  EXPECT_EQ(cells_.Get(cell_id_)->offset.executions, 0);
}

TEST_F(ExecutionRunnerTest, ACancelStopsTheWait) {
  const Job job = ExecuteJob(PlanJob(), "live");
  std::thread client([&] {
    EXPECT_TRUE(WaitFor([&] { return cells_.Pending(job.id)->has_value(); }));
    EXPECT_TRUE(jobs_.RequestCancel(job.id, kT0).ok());
  });
  ExecutionRunContext ctx = Context(job);
  Result<std::string> summary = RunExecution(ctx);
  client.join();
  EXPECT_EQ(summary.status().code(), StatusCode::kCancelled);
  EXPECT_TRUE(ctx.canceled);
}

TEST_F(ExecutionRunnerTest, ARestartIsMarkedOrRefusedLive) {
  const std::string plan = PlanJob();
  const Job sim = ExecuteJob(plan, "simulate");
  ASSERT_TRUE(jobs_.AppendEvent(sim.id, "we", "segment", "{}", kT0).ok());  // an earlier run
  ExecutionRunContext ctx = Context(sim);
  ASSERT_TRUE(RunExecution(ctx).ok());
  const std::vector<JobEvent> events = Events(sim.id);
  EXPECT_EQ(Count(events, "restart"), 1);

  const Job live = ExecuteJob(plan, "live");
  ASSERT_TRUE(jobs_.AppendEvent(live.id, "we", "segment", "{}", kT0).ok());
  ExecutionRunContext live_ctx = Context(live);
  Result<std::string> refused = RunExecution(live_ctx);
  EXPECT_EQ(refused.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(refused.status().message().find("does not restart"), std::string::npos);
}

TEST_F(ExecutionRunnerTest, ThePlanJobMustBeASucceededPackJob) {
  NewJob queued;
  queued.order_json = kOrder;
  queued.now_ms = kT0;
  const std::string id = jobs_.Create(queued, 0)->job.id;
  api::ExecutionRequest r;
  r.plan_job = id;
  r.cell = json::parse(api::CellToJson(exec::KukaKr120R2500Pro()).dump());
  r.cell_reference = "kr120r2500pro";
  NewJob j;
  j.kind = JobKind::kExecute;
  j.order_json = api::ExecutionRequestToJson(r);
  j.now_ms = kT0 + 1;
  ASSERT_TRUE(jobs_.Create(j, 0).ok());
  (void)jobs_.ClaimNext("wp", 10'000, kT0);  // the pack job, left running
  Result<std::optional<Job>> claimed = jobs_.ClaimNext("we", 10'000, kT0);
  ASSERT_TRUE(claimed.ok() && claimed->has_value());
  ExecutionRunContext ctx = Context(**claimed);
  Result<std::string> summary = RunExecution(ctx);
  EXPECT_EQ(summary.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(summary.status().message().find("not a succeeded pack job"), std::string::npos);
}

}  // namespace
}  // namespace jp::service
