// The worker pool against a MemoryJobStore: real orders through RunJob, and injected runners
// where timing must be controlled (long jobs, cancellation, shutdown).
#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "service/common/env.h"
#include "service/store/memory_job_store.h"
#include "service/worker/worker_pool.h"

namespace jp::service {
namespace {

using namespace std::chrono_literals;

const std::string kSmallOrder =
    R"({"order_id":"PO-7","bin":{"size":[100,100,100]},"items":[{"sku":"A","size":[50,50,50],"quantity":6}]})";

std::string BigOrder(int units) {
  return R"({"order_id":"PO-big","bin":{"size":[1200,1000,1000]},"items":[)"
         R"({"sku":"S","size":[30,20,10],"quantity":)" +
         std::to_string(units) + "}]}";
}

// Polls `pred` until it holds or `timeout` passes.
bool WaitFor(const std::function<bool()>& pred, std::chrono::milliseconds timeout = 20s) {
  auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return pred();
}

// A runner that ticks progress every 5 ms until told to stop (progress returns false) or it has
// ticked `ticks` times.
Result<std::string> SlowRunner(int ticks, const ProgressFn& progress) {
  for (int i = 1; i <= ticks; ++i) {
    std::this_thread::sleep_for(5ms);
    if (progress && !progress(i, ticks)) return Status::Cancelled("canceled");
  }
  return std::string("{\"plan\":true}");
}

class WorkerPoolTest : public ::testing::Test {
 protected:
  std::string Enqueue(const std::string& body = kSmallOrder, std::int64_t total = 6) {
    NewJob j;
    j.order_json = body;
    j.body_sha256 = "x";
    j.total = total;
    j.now_ms = env_.NowMs() + seq_++;  // distinct times keep claim order predictable
    auto r = store_.Create(j, 0);
    EXPECT_TRUE(r.ok());
    return r->job.id;
  }
  JobStatus StatusOf(const std::string& id) { return store_.Get(id)->status; }
  bool IsDone(const std::string& id) { return IsFinished(StatusOf(id)); }

  WorkerPoolOptions Options(int workers = 2) {
    WorkerPoolOptions o;
    o.workers = workers;
    o.poll_interval = 20ms;
    o.heartbeat_interval = 10ms;
    return o;
  }

  FakeEnv env_;  // the clock of store, pools and test alike: leases expire when told to
  MemoryJobStore store_{env_};
  int seq_ = 0;
};

TEST_F(WorkerPoolTest, RunsRealOrdersToACheckedPlan) {
  WorkerPool pool(store_, Options(), env_);
  pool.Start();
  std::string a = Enqueue(), b = Enqueue();
  pool.Wake();
  ASSERT_TRUE(WaitFor([&] { return IsDone(a) && IsDone(b); }));
  for (const std::string& id : {a, b}) {
    Job j = *store_.Get(id);
    EXPECT_EQ(j.status, JobStatus::kSucceeded) << j.error;
    EXPECT_NE(j.result_json.find("\"bins\""), std::string::npos);
    EXPECT_EQ(j.placed, 6);
    EXPECT_EQ(j.attempts, 1);
    EXPECT_GT(j.finished_at_ms, 0);
  }
  pool.Stop(1s);
}

TEST_F(WorkerPoolTest, WakeLetsAnIdleWorkerClaimAtOnce) {
  WorkerPoolOptions o = Options(1);
  o.poll_interval = 30s;  // without Wake the job would wait this long
  WorkerPool pool(store_, o, env_);
  pool.Start();
  ASSERT_TRUE(WaitFor([&] { return pool.alive() == 1; }));
  std::this_thread::sleep_for(50ms);  // the worker is now idle, waiting
  std::string id = Enqueue();
  pool.Wake();
  EXPECT_TRUE(WaitFor([&] { return IsDone(id); }, 5s));
  pool.Stop(1s);
}

TEST_F(WorkerPoolTest, InvalidOrderFailsWithTheValidationMessage) {
  WorkerPool pool(store_, Options(1), env_);
  pool.Start();
  std::string id = Enqueue(R"({"bin":{"size":[1,1,1]},"items":[]})");
  ASSERT_TRUE(WaitFor([&] { return IsDone(id); }));
  Job j = *store_.Get(id);
  EXPECT_EQ(j.status, JobStatus::kFailed);
  EXPECT_NE(j.error.find("invalid order"), std::string::npos) << j.error;
  pool.Stop(1s);
}

TEST_F(WorkerPoolTest, TimeBudgetFailsTheJobWithTheReason) {
  WorkerPoolOptions o = Options(1);
  o.job_time_budget = 100ms;
  WorkerPool pool(store_, o, env_);
  pool.Start();
  std::string id = Enqueue(BigOrder(100'000), 100'000);
  ASSERT_TRUE(WaitFor([&] { return IsDone(id); }, 60s));
  Job j = *store_.Get(id);
  EXPECT_EQ(j.status, JobStatus::kFailed);
  EXPECT_NE(j.error.find("time budget of 100 ms exhausted after"), std::string::npos) << j.error;
  pool.Stop(1s);
}

TEST_F(WorkerPoolTest, CancelStopsARunningRealJob) {
  WorkerPool pool(store_, Options(1), env_);
  pool.Start();
  std::string id = Enqueue(BigOrder(100'000), 100'000);
  ASSERT_TRUE(
      WaitFor([&] { return StatusOf(id) == JobStatus::kRunning && store_.Get(id)->placed > 0; }));
  auto c = store_.RequestCancel(id, env_.NowMs());
  ASSERT_TRUE(c.ok());
  if (c->status == JobStatus::kRunning) {  // it may have finished in between on a fast machine
    ASSERT_TRUE(WaitFor([&] { return IsDone(id); }));
    Job j = *store_.Get(id);
    EXPECT_EQ(j.status, JobStatus::kCanceled);
    EXPECT_EQ(j.error, "canceled by request while running");
    EXPECT_LT(j.placed, 100'000);
  }
  pool.Stop(1s);
}

TEST_F(WorkerPoolTest, ProgressIsVisibleWhileTheJobRuns) {
  WorkerPoolOptions o = Options(1);
  o.runner = [](const std::string&, const RunOptions&, const ProgressFn& p) {
    return SlowRunner(200, p);
  };
  WorkerPool pool(store_, o, env_);
  pool.Start();
  std::string id = Enqueue("{}", 200);
  EXPECT_TRUE(WaitFor([&] {
    Job j = *store_.Get(id);
    return j.status == JobStatus::kRunning && j.placed > 0 && j.placed < 200;
  }));
  EXPECT_EQ(pool.busy(), 1);  // most of its ~1 s of ticks are still ahead
  ASSERT_TRUE(WaitFor([&] { return IsDone(id); }));
  Job j = *store_.Get(id);
  EXPECT_EQ(j.status, JobStatus::kSucceeded);
  EXPECT_EQ(j.placed, 200) << "the last tick always reaches the store";
  EXPECT_EQ(j.result_json, "{\"plan\":true}");
  pool.Stop(1s);
}

TEST_F(WorkerPoolTest, RunnerErrorsFailTheJobAndExceptionsDoNotKillTheWorker) {
  WorkerPoolOptions o = Options(1);
  o.runner = [](const std::string& body, const RunOptions&,
                const ProgressFn&) -> Result<std::string> {
    if (body == "throw") throw std::runtime_error("boom");
    return Status::Internal("the plan failed the independent checker (1 violations): overlap");
  };
  WorkerPool pool(store_, o, env_);
  pool.Start();
  std::string a = Enqueue("throw"), b = Enqueue("{}");
  ASSERT_TRUE(WaitFor([&] { return IsDone(a) && IsDone(b); }));
  EXPECT_EQ(store_.Get(a)->status, JobStatus::kFailed);
  EXPECT_NE(store_.Get(a)->error.find("boom"), std::string::npos);
  EXPECT_EQ(store_.Get(b)->error,
            "the plan failed the independent checker (1 violations): overlap");
  EXPECT_EQ(pool.alive(), 1);
  pool.Stop(1s);
}

TEST_F(WorkerPoolTest, StopWaitsForJobsThatFinishWithinGrace) {
  WorkerPoolOptions o = Options(1);
  o.runner = [](const std::string&, const RunOptions&, const ProgressFn& p) {
    return SlowRunner(30, p);
  };
  WorkerPool pool(store_, o, env_);
  pool.Start();
  std::string id = Enqueue();
  ASSERT_TRUE(WaitFor([&] { return StatusOf(id) == JobStatus::kRunning; }));
  pool.Stop(5s);
  EXPECT_EQ(StatusOf(id), JobStatus::kSucceeded);
  EXPECT_EQ(pool.alive(), 0);
  EXPECT_EQ(pool.busy(), 0);
}

TEST_F(WorkerPoolTest, StopAfterGraceRequeuesUnfinishedJobsWithoutCountingAnAttempt) {
  WorkerPoolOptions o = Options(2);
  o.runner = [](const std::string&, const RunOptions&, const ProgressFn& p) {
    return SlowRunner(1'000'000, p);  // never finishes on its own
  };
  WorkerPool pool(store_, o, env_);
  pool.Start();
  std::string a = Enqueue(), b = Enqueue(), c = Enqueue();
  ASSERT_TRUE(WaitFor([&] { return store_.Counts()->running == 2; }));
  EXPECT_EQ(pool.busy(), 2);
  auto start = std::chrono::steady_clock::now();
  pool.Stop(100ms);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 3s);
  auto counts = store_.Counts();
  EXPECT_EQ(counts->queued, 3);
  EXPECT_EQ(counts->running, 0);
  for (const std::string& id : {a, b, c}) EXPECT_EQ(store_.Get(id)->attempts, 0) << id;
  EXPECT_EQ(pool.alive(), 0);
}

TEST_F(WorkerPoolTest, ManyJobsOverSeveralWorkersRunExactlyOnce) {
  std::mutex mu;
  std::map<std::string, int> runs;
  WorkerPoolOptions o = Options(4);
  o.runner = [&](const std::string& body, const RunOptions&,
                 const ProgressFn& p) -> Result<std::string> {
    {
      std::lock_guard<std::mutex> lock(mu);
      ++runs[body];
    }
    p(1, 1);
    return "{\"echo\":" + body + "}";
  };
  WorkerPool pool(store_, o, env_);
  pool.Start();
  constexpr int kJobs = 200;
  for (int i = 0; i < kJobs; ++i) {
    Enqueue(std::to_string(i), 1);
    if (i % 10 == 0) pool.Wake();
  }
  ASSERT_TRUE(WaitFor([&] { return store_.Counts()->succeeded == kJobs; }, 60s));
  pool.Stop(1s);
  ASSERT_EQ(runs.size(), static_cast<std::size_t>(kJobs));
  for (const auto& [body, n] : runs) EXPECT_EQ(n, 1) << body;
  auto page = store_.List(JobStatus::kSucceeded, 1, "");
  Job newest = *store_.Get(page->jobs[0].id);
  EXPECT_EQ(newest.result_json, "{\"echo\":" + newest.order_json + "}");
}

TEST_F(WorkerPoolTest, TheReaperRecoversJobsWhoseWorkerDied) {
  std::string id = Enqueue();
  ASSERT_TRUE(store_.ClaimNext("dead-worker", 10'000, env_.NowMs()).ok());
  WorkerPoolOptions o = Options(1);
  o.reap_interval = 10ms;
  WorkerPool pool(store_, o, env_);
  pool.Start();
  // The dead worker's lease is live: a new pool (a restart, another replica) leaves it alone.
  EXPECT_FALSE(WaitFor([&] { return StatusOf(id) != JobStatus::kRunning; }, 200ms));
  env_.Advance(10'001ms);  // now it has run out
  ASSERT_TRUE(WaitFor([&] { return IsDone(id); }));
  Job j = *store_.Get(id);
  EXPECT_EQ(j.status, JobStatus::kSucceeded);
  EXPECT_EQ(j.attempts, 2);
  pool.Stop(1s);
}

TEST_F(WorkerPoolTest, ACancelRequestedBeforeARequeueIsHonoredOnTheNextClaim) {
  std::string id = Enqueue();
  ASSERT_TRUE(store_.ClaimNext("old", 10'000, env_.NowMs()).ok());
  ASSERT_TRUE(store_.RequestCancel(id, env_.NowMs()).ok());
  ASSERT_TRUE(store_.Requeue(id, "old").ok());
  std::atomic<int> runs{0};
  WorkerPoolOptions o = Options(1);
  o.runner = [&](const std::string&, const RunOptions&, const ProgressFn&) -> Result<std::string> {
    ++runs;
    return std::string("{}");
  };
  WorkerPool pool(store_, o, env_);
  pool.Start();
  ASSERT_TRUE(WaitFor([&] { return IsDone(id); }));
  EXPECT_EQ(StatusOf(id), JobStatus::kCanceled);
  EXPECT_EQ(runs.load(), 0);
  pool.Stop(1s);
}

TEST_F(WorkerPoolTest, AliveCountsWorkersAndStopIsIdempotent) {
  WorkerPool pool(store_, Options(3), env_);
  EXPECT_EQ(pool.alive(), 0);
  pool.Start();
  pool.Start();  // a second Start does nothing
  EXPECT_TRUE(WaitFor([&] { return pool.alive() == 3; }));
  // Claiming counts as busy: a worker may be between its first ClaimNext and going idle.
  EXPECT_TRUE(WaitFor([&] { return pool.busy() == 0; }));
  pool.Stop(0ms);
  EXPECT_EQ(pool.alive(), 0);
  pool.Stop(0ms);
}

// Readiness must not depend on the scheduler: the workers run at the lowest priority, so on a
// loaded machine a just-started thread may not run for seconds. A pool counts its workers alive
// as soon as Start() returns, before any of its threads has necessarily run a single instruction.
TEST_F(WorkerPoolTest, AliveAsSoonAsStartReturns) {
  for (int round = 0; round < 5; ++round) {
    WorkerPool pool(store_, Options(32), env_);
    pool.Start();
    EXPECT_EQ(pool.alive(), 32) << "round " << round;  // no waiting: that is the point
    pool.Stop(0ms);
    EXPECT_EQ(pool.alive(), 0);
  }
}

TEST_F(WorkerPoolTest, TheReaperRenewsTheLeaseOfAJobWhosePlannerIsQuiet) {
  std::string id = Enqueue();
  std::atomic<bool> release{false};
  WorkerPoolOptions o = Options(1);
  o.lease = 10s;
  o.reap_interval = 10ms;
  o.runner = [&](const std::string&, const RunOptions&, const ProgressFn&) -> Result<std::string> {
    while (!release) std::this_thread::sleep_for(1ms);  // one long step, no progress ticks
    return std::string("{}");
  };
  WorkerPool pool(store_, o, env_);
  pool.Start();
  pool.Wake();
  ASSERT_TRUE(WaitFor([&] { return StatusOf(id) == JobStatus::kRunning; }));
  for (int step = 0; step < 8; ++step) {  // 32 s of fake time: three leases over
    env_.Advance(4s);
    const std::int64_t now = env_.NowMs();
    ASSERT_TRUE(WaitFor([&] { return store_.Get(id)->lease_expires_ms > now + 5'000; }))
        << "step " << step;
    EXPECT_EQ(*store_.RecoverExpired(now, 3), 0);
  }
  release = true;
  ASSERT_TRUE(WaitFor([&] { return IsDone(id); }));
  EXPECT_EQ(StatusOf(id), JobStatus::kSucceeded);
  EXPECT_EQ(store_.Get(id)->attempts, 1);
  pool.Stop(1s);
}

TEST_F(WorkerPoolTest, BetterPlansAreLoggedAsBestEventsAtMostOncePerHeartbeat) {
  WorkerPoolOptions o = Options(1);
  o.heartbeat_interval = 1h;  // so only the first of the three reports may be written
  o.runner = [](const std::string&, const RunOptions& run,
                const ProgressFn&) -> Result<std::string> {
    for (int bins = 5; bins >= 3; --bins) run.new_solution(api::PlanSummary{bins, 40, 0.5});
    return std::string("{\"plan\":true}");
  };
  WorkerPool pool(store_, o, env_);
  pool.Start();
  std::string id = Enqueue();
  pool.Wake();
  ASSERT_TRUE(WaitFor([&] { return IsDone(id); }));
  pool.Stop(1s);
  Result<std::vector<JobEvent>> events = store_.ReadEvents(id, 0, 100);
  ASSERT_TRUE(events.ok());
  std::vector<std::string> best;
  for (const JobEvent& e : *events) {
    if (e.type == "best") best.push_back(e.payload);
  }
  ASSERT_EQ(best.size(), 1u);
  EXPECT_EQ(best[0], R"({"bins":5,"placed":40,"utilization":0.5})");
}

TEST_F(WorkerPoolTest, ARealSearchLogsItsBestSoFarPlans) {
  WorkerPoolOptions o = Options(1);
  o.heartbeat_interval = 0ms;  // log every improvement
  WorkerPool pool(store_, o, env_);
  pool.Start();
  // Small enough for the automatic order search, which reports each better plan.
  std::string id =
      Enqueue(R"({"bin":{"size":[10,10,10]},"items":[{"sku":"A","size":[6,5,4],"quantity":9},)"
              R"({"sku":"B","size":[4,4,7],"quantity":7}]})",
              16);
  pool.Wake();
  ASSERT_TRUE(WaitFor([&] { return IsDone(id); }));
  pool.Stop(1s);
  EXPECT_EQ(StatusOf(id), JobStatus::kSucceeded);
  Result<std::vector<JobEvent>> events = store_.ReadEvents(id, 0, 1000);
  ASSERT_TRUE(events.ok());
  int best = 0;
  for (const JobEvent& e : *events) best += e.type == "best";
  EXPECT_GE(best, 1);
}

}  // namespace
}  // namespace jp::service
