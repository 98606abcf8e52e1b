// A pool of packing threads that claim queued jobs from the JobStore, run the core planner with a
// time budget, report progress through the store (which also renews the lease and carries
// cancellation), verify the plan with the core's checker and finish the job.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "service/job_store.h"

namespace jp::service {

struct WorkerPoolOptions {
  int workers = 2;
  std::chrono::milliseconds job_time_budget{60'000};
  std::chrono::milliseconds lease{30'000};
  std::chrono::milliseconds poll_interval{200};  // idle workers look for work this often
  int max_attempts = 3;
  std::int64_t max_units = 0;  // 0: the core's limit
};

class WorkerPool {
 public:
  WorkerPool(JobStore& store, WorkerPoolOptions options);
  ~WorkerPool();  // Stop(0) if still running
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void Start();
  void Wake();  // a job was queued: let an idle worker claim it now
  // Stop claiming; give running jobs `grace` to finish, then cancel them and put them back in
  // the queue. Returns when every thread has exited.
  void Stop(std::chrono::milliseconds grace);

  int busy() const { return busy_.load(); }
  int alive() const { return alive_.load(); }

 private:
  void Run(int index);
  void Process(const Job& job, const std::string& worker);

  JobStore& store_;
  WorkerPoolOptions options_;
  std::vector<std::thread> threads_;
  std::mutex mu_;
  std::condition_variable wake_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> abandon_{false};  // grace elapsed: cancel running jobs and requeue them
  std::atomic<int> busy_{0};
  std::atomic<int> alive_{0};
};

}  // namespace jp::service
