#include "service/worker/worker_pool.h"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include <nlohmann/json.hpp>

#include "service/common/log.h"
#include "service/worker/order_cell.h"

namespace jp::service {

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

WorkerPool::WorkerPool(JobStore& store, WorkerPoolOptions options, Env& env)
    : store_(store),
      env_(env),
      options_(std::move(options)),
      name_prefix_("w" + RandomHex(env, 6) + "-") {
  if (!options_.runner) options_.runner = RunJob;
  if (!options_.execution_runner) options_.execution_runner = RunExecution;
}

WorkerPool::~WorkerPool() { Stop(std::chrono::milliseconds(0)); }

void WorkerPool::Start() {
  std::lock_guard<std::mutex> lock(mu_);
  if (started_) return;
  started_ = true;
  // A worker counts as alive from the moment its thread exists, not from when the scheduler first
  // runs it: the threads run at the lowest priority, so on a busy machine that can take seconds,
  // and /readyz must not report a healthy, merely busy pool as dead. Run() decrements on exit.
  for (int i = 0; i < std::max(1, options_.workers); ++i) {
    ++alive_;
    try {
      threads_.emplace_back([this, i] { Run(i); });
    } catch (...) {
      --alive_;
      throw;
    }
  }
  reaper_ = std::thread([this] { Reap(); });
  store_.SetQueuedHook([this] { Wake(); });  // jobs queued by other replicas
}

void WorkerPool::Wake() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++wake_generation_;
  }
  wake_.notify_all();
}

void WorkerPool::Stop(std::chrono::milliseconds grace) {
  {
    std::unique_lock<std::mutex> lock(mu_);
    if (!started_ || stopped_) return;
    stopped_ = true;
    stopping_ = true;
    wake_.notify_all();
    drained_.wait_for(lock, grace, [this] { return busy_.load() == 0; });
    abandon_ = true;  // what still runs is canceled at its next progress tick and requeued
  }
  store_.SetQueuedHook({});
  for (std::thread& t : threads_) t.join();
  reaper_.join();
  threads_.clear();
}

namespace {

// Packing is throughput work and HTTP answers are latency work: on a small machine the packing
// threads must yield the cores to the I/O threads at once. On Linux, nice and SCHED_BATCH apply
// per thread. Failure only costs latency, so it is ignored.
void LowerPackingPriority() {
  sched_param param{};
  (void)pthread_setschedparam(pthread_self(), SCHED_BATCH, &param);
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
}

}  // namespace

void WorkerPool::Run(int index) {
  const std::string worker = name_prefix_ + std::to_string(index);
  LowerPackingPriority();
  for (;;) {
    std::uint64_t seen;
    {
      // Claiming counts as busy, so Stop's grace covers a job claimed just as it began.
      std::lock_guard<std::mutex> lock(mu_);
      if (stopping_) break;
      seen = wake_generation_;
      ++busy_;
    }
    Result<std::optional<Job>> claimed =
        store_.ClaimNext(worker, options_.lease.count(), env_.NowMs());
    const bool got = claimed.ok() && claimed->has_value();
    if (got) Process(**claimed, worker);
    {
      std::lock_guard<std::mutex> lock(mu_);
      --busy_;
    }
    drained_.notify_all();
    if (got) continue;
    if (!claimed.ok()) {
      LogJson("error", {{"msg", "claiming a job failed"},
                        {"worker", worker},
                        {"error", claimed.status().message()}});
    }
    std::unique_lock<std::mutex> lock(mu_);
    wake_.wait_for(lock, options_.poll_interval,
                   [&] { return stopping_.load() || wake_generation_ != seen; });
  }
  --alive_;
}

void WorkerPool::Process(const Job& job, const std::string& worker) {
  if (job.cancel_requested) {  // canceled while it waited to be requeued after a shutdown
    Finish(job, worker, JobStatus::kCanceled, "", "canceled by request");
    return;
  }
  const auto started = Clock::now();
  auto last_beat = started;
  bool lost = false;              // the store says this worker no longer holds the job
  bool cancel_requested = false;  // the client asked to cancel
  {
    std::lock_guard<std::mutex> lock(mu_);
    running_[worker] = Running{job.id, 0, job.total, env_.NowMs()};
  }
  ProgressFn progress = [&](std::int64_t placed, std::int64_t total) {
    if (abandon_) return false;
    const auto now = Clock::now();
    if (placed != total && now - last_beat < options_.heartbeat_interval) return true;
    last_beat = now;
    const std::int64_t now_ms = env_.NowMs();
    {
      std::lock_guard<std::mutex> lock(mu_);
      running_[worker] = Running{job.id, placed, total, now_ms};
    }
    Result<Job> beat =
        store_.Heartbeat(job.id, worker, placed, total, options_.lease.count(), now_ms);
    if (!beat.ok()) {
      const StatusCode code = beat.status().code();
      lost = code == StatusCode::kNotFound || code == StatusCode::kFailedPrecondition;
      return !lost;  // a transient store error: keep going, the lease is still ours for a while
    }
    cancel_requested = beat->cancel_requested;
    return !cancel_requested;
  };

  // Best-so-far plans go to the job's event log ("best"), at most one per heartbeat interval:
  // a search may improve hundreds of times a second, and each append is a durable write.
  auto last_best = started - options_.heartbeat_interval;
  RunOptions run{options_.job_time_budget, options_.max_units, {}};
  run.new_solution = [&](const api::PlanSummary& best) {
    const auto now = Clock::now();
    if (now - last_best < options_.heartbeat_interval) return;
    last_best = now;
    nlohmann::json payload = {{"bins", best.bins},
                              {"placed", best.placed},
                              {"utilization", std::round(best.utilization * 1e4) / 1e4}};
    Result<std::int64_t> appended =
        store_.AppendEvent(job.id, worker, "best", payload.dump(), env_.NowMs());
    (void)appended;  // a lost progress note is harmless; the result is what counts
  };

  Result<std::string> plan = Status::Internal("the runner did not return");
  try {
    if (job.kind == JobKind::kExecute) {
      // No time budget: an execution lasts as long as its cell works (bounded by its placements
      // and, live, by the observation timeout).
      ExecutionRunContext context;
      context.jobs = &store_;
      context.cells = options_.cells;
      context.env = &env_;
      context.job = job;
      context.worker = worker;
      context.flush_interval = options_.heartbeat_interval;
      context.observation_poll = options_.observation_poll;
      context.heartbeat = [&](std::int64_t placed, bool force) {
        if (force) last_beat = started - 2 * options_.heartbeat_interval;
        return progress(placed, job.total);
      };
      if (!options_.cells) {
        plan = Status::FailedPrecondition("this server has no cell store");
      } else {
        plan = options_.execution_runner(context);
      }
      if (!plan.ok() && context.canceled) plan = Status::Cancelled("canceled");
    } else {
      Result<std::optional<exec::Cell>> cell =
          StoredCellOfOrder(job.order_json, job.owner, options_.cells);
      if (!cell.ok()) {
        plan = cell.status();
      } else {
        run.stored_cell = std::move(*cell);
        plan = options_.runner(job.order_json, run, progress);
      }
    }
  } catch (const std::exception& e) {  // e.g. std::bad_alloc on a huge order: fail the job
    plan = Status::Internal(std::string("internal error while packing: ") + e.what());
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    running_.erase(worker);
  }
  if (lost) {
    LogJson("warn", {{"msg", "job lease lost"}, {"job", job.id}, {"worker", worker}});
    return;
  }
  const bool canceled = !plan.ok() && plan.status().code() == StatusCode::kCancelled;
  if (canceled && !cancel_requested && abandon_) {
    Status s = store_.Requeue(job.id, worker);
    if (s.ok()) LogJson("info", {{"msg", "job requeued at shutdown"}, {"job", job.id}});
    else
      LogJson("error",
              {{"msg", "requeue at shutdown failed"}, {"job", job.id}, {"error", s.message()}});
    return;
  }
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - started).count();
  if (plan.ok()) {
    Finish(job, worker, JobStatus::kSucceeded, *plan, "");
  } else if (canceled) {
    Finish(job, worker, JobStatus::kCanceled, "", "canceled by request while running");
  } else {
    Finish(job, worker, JobStatus::kFailed, "", plan.status().message());
  }
  LogJson("info", {{"msg", "job finished"},
                   {"job", job.id},
                   {"worker", worker},
                   {"status", plan.ok()  ? "succeeded"
                              : canceled ? "canceled"
                                         : "failed"},
                   {"ms", static_cast<std::int64_t>(ms)}});
}

void WorkerPool::Finish(const Job& job, const std::string& worker, JobStatus status,
                        const std::string& plan, const std::string& error) {
  // Retry transient store errors briefly; if they persist the lease expires and the reaper
  // requeues the job, so the work is redone rather than lost.
  for (int attempt = 0; attempt < 3; ++attempt) {
    Status s = store_.Finish(job.id, worker, status, plan, error, env_.NowMs());
    if (s.ok() || s.code() != StatusCode::kUnavailable) {
      if (!s.ok()) {
        LogJson("error",
                {{"msg", "finishing a job failed"}, {"job", job.id}, {"error", s.message()}});
      }
      return;
    }
    env_.SleepFor(std::chrono::milliseconds(100 << attempt));
  }
  LogJson("error", {{"msg", "finishing a job failed; its lease will expire"}, {"job", job.id}});
}

void WorkerPool::RenewLeases() {
  // A planner step may run longer than a lease without a progress tick; the lease must not
  // lapse meanwhile, or another replica would run the job a second time.
  const std::int64_t now_ms = env_.NowMs();
  const std::int64_t stale_ms = options_.lease.count() / 3;
  std::vector<std::pair<std::string, Running>> due;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (auto& [worker, run] : running_) {
      if (now_ms - run.last_beat_ms < stale_ms) continue;
      run.last_beat_ms = now_ms;
      due.emplace_back(worker, run);
    }
  }
  for (const auto& [worker, run] : due) {
    Result<Job> beat =
        store_.Heartbeat(run.job_id, worker, run.placed, run.total, options_.lease.count(), now_ms);
    if (!beat.ok() && beat.status().code() != StatusCode::kFailedPrecondition &&
        beat.status().code() != StatusCode::kNotFound) {
      LogJson("warn", {{"msg", "lease renewal failed"},
                       {"job", run.job_id},
                       {"error", beat.status().message()}});
    }
  }
}

void WorkerPool::Reap() {
  // Often enough that an expired lease is noticed, and a live one renewed, well within one
  // lease time.
  const auto period =
      options_.reap_interval.count() > 0
          ? options_.reap_interval
          : std::min<std::chrono::milliseconds>(
                std::max<std::chrono::milliseconds>(options_.lease / 4, options_.poll_interval),
                std::chrono::milliseconds(2'500));
  for (;;) {
    RenewLeases();
    Result<std::int64_t> recovered = store_.RecoverExpired(env_.NowMs(), options_.max_attempts);
    if (!recovered.ok()) {
      LogJson("error", {{"msg", "lease recovery failed"}, {"error", recovered.status().message()}});
    } else if (*recovered > 0) {
      LogJson("info", {{"msg", "recovered jobs with expired leases"}, {"count", *recovered}});
      Wake();
    }
    std::unique_lock<std::mutex> lock(mu_);
    if (wake_.wait_for(lock, period, [this] { return stopping_.load(); })) return;
  }
}

}  // namespace jp::service
