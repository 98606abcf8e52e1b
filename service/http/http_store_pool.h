// The "store pool": the threads on which every JobStore call (and order parsing) runs, so a slow
// fsync never blocks an I/O thread and concurrent writes can share one commit in the store.
#pragma once

#include <chrono>
#include <functional>
#include <memory>

namespace jp::service {

class StorePool {
 public:
  explicit StorePool(int threads);
  ~StorePool();  // Stop()
  StorePool(const StorePool&) = delete;
  StorePool& operator=(const StorePool&) = delete;

  void Post(std::function<void()> task);
  // Runs `task` on the pool after `delay` (never blocks a thread while waiting).
  void After(std::chrono::milliseconds delay, std::function<void()> task);
  // Abandons queued tasks and timers, waits for running ones. Idempotent.
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jp::service
