// The core's only way to run work in parallel: on exactly the number of threads its parameters
// give (Params::threads), the calling thread included, and none beyond it.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace jp {

// Calls task(0) .. task(count - 1), each once, on min(threads, count) threads (the caller is
// one of them; with threads <= 1 it runs them in order on the caller); returns when all are done.
// Tasks must not throw.
void ParallelFor(int threads, int count, const std::function<void(int)>& task);

// The same for many small batches: the threads - 1 helpers are started once and wait between
// batches, so a batch costs a wake-up rather than thread starts.
class ThreadTeam {
 public:
  explicit ThreadTeam(int threads);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  void Run(int count, const std::function<void(int)>& task);

 private:
  void Work();
  void Help();

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable start_, finished_;
  std::uint64_t generation_ = 0;
  std::size_t done_ = 0;
  bool stop_ = false;
  const std::function<void(int)>* task_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};
};

}  // namespace jp
