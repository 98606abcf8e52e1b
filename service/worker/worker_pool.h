// A pool of packing threads that claim queued jobs from the JobStore, run the core planner with a
// time budget, report progress through the store (which also renews the lease and carries
// cancellation), verify the plan with the core's checker and finish the job.
//
// Shutdown never loses a job: Stop(grace) stops claiming, waits up to `grace`, then cancels the
// still-running jobs through their progress callback and Requeues them. Requeue does not count
// the attempt (the store decrements it), so only crashes count towards max_attempts; those are
// caught by the lease reaper (RecoverExpired every few seconds, on expired leases only, so a
// job another replica holds is never touched). The reaper thread also renews the leases of this
// pool's running jobs when their planner has not ticked progress for a third of a lease, so a
// crashed replica's jobs run again within about lease + reaper period (10 s + 2.5 s by default).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <map>

#include "service/common/env.h"
#include "service/store/cell_store.h"
#include "service/store/job_store.h"
#include "service/worker/execution_runner.h"
#include "service/worker/job_runner.h"
#include "service/worker/worker_monitor.h"

namespace jp::service {

struct WorkerPoolOptions {
  int workers = 2;
  std::chrono::milliseconds job_time_budget{60'000};
  std::chrono::milliseconds lease{10'000};
  std::chrono::milliseconds poll_interval{200};  // idle workers look for work this often
  int max_attempts = 3;
  std::int64_t max_units = 0;  // 0: the core's limit
  // Progress (and the lease renewal riding on it) reaches the store at most this often.
  std::chrono::milliseconds heartbeat_interval{200};
  // How often the reaper recovers expired leases and renews quiet ones; zero: derived from the
  // lease (a quarter of it, at least poll_interval, at most 2.5 s).
  std::chrono::milliseconds reap_interval{0};
  // How a claimed job is run; empty means RunJob. Tests inject slow or failing runners.
  std::function<Result<std::string>(const std::string& order_json, const RunOptions& options,
                                    const ProgressFn& progress)>
      runner;
  // Execute jobs (kind execute): their cells, learned offsets and live observations. Null: such
  // jobs fail ("this server has no cell store").
  CellStore* cells = nullptr;
  // How a claimed execute job is run; empty means RunExecution. Tests inject doubles.
  std::function<Result<std::string>(ExecutionRunContext& context)> execution_runner;
  std::chrono::milliseconds observation_poll{250};  // ExecutionRunContext::observation_poll
};

class WorkerPool final : public WorkerMonitor {
 public:
  WorkerPool(JobStore& store, WorkerPoolOptions options, Env& env = RealEnv());
  ~WorkerPool();  // Stop(0) if still running
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void Start();
  void Wake() override;  // a job was queued: let an idle worker claim it now
  // Stop claiming; give running jobs `grace` to finish, then cancel them and put them back in
  // the queue. Returns when every thread has exited.
  void Stop(std::chrono::milliseconds grace);

  int busy() const override { return busy_.load(); }
  // Worker threads started and not yet exited (a busy or not-yet-scheduled worker is alive).
  int alive() const override { return alive_.load(); }

 private:
  void Run(int index);
  void Process(const Job& job, const std::string& worker);
  void Finish(const Job& job, const std::string& worker, JobStatus status, const std::string& plan,
              const std::string& error);
  void Reap();         // the lease reaper thread
  void RenewLeases();  // heartbeats for running jobs whose planner has been quiet (reaper)

  // A job a worker of this pool is running, and its last reported progress (mu_).
  struct Running {
    std::string job_id;
    std::int64_t placed = 0, total = 0;
    std::int64_t last_beat_ms = 0;
  };

  JobStore& store_;
  Env& env_;
  WorkerPoolOptions options_;
  std::vector<std::thread> threads_;
  std::mutex mu_;
  std::condition_variable wake_;            // idle workers and the reaper wait here
  std::condition_variable drained_;         // Stop waits here for busy_ to reach 0
  std::uint64_t wake_generation_ = 0;       // bumped by Wake() so a wake-up is never missed (mu_)
  bool started_ = false, stopped_ = false;  // (mu_)
  std::map<std::string, Running> running_;  // by worker name (mu_)
  std::string name_prefix_;  // unique per pool instance, so old leases never match new workers
  std::thread reaper_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> abandon_{false};  // grace elapsed: cancel running jobs and requeue them
  std::atomic<int> busy_{0};
  std::atomic<int> alive_{0};
};

}  // namespace jp::service
