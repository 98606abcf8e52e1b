#include "core/parallel.h"

namespace jp {

void ParallelFor(int threads, int count, const std::function<void(int)>& task) {
  ThreadTeam team(std::min(threads, count));
  team.Run(count, task);
}

ThreadTeam::ThreadTeam(int threads) {
  for (int t = 1; t < threads; ++t) helpers_.emplace_back([this] { Help(); });
}

ThreadTeam::~ThreadTeam() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void ThreadTeam::Run(int count, const std::function<void(int)>& task) {
  if (helpers_.empty() || count <= 1) {
    for (int i = 0; i < count; ++i) task(i);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    task_ = &task;
    count_ = count;
    next_ = 0;
    done_ = 0;
    ++generation_;
  }
  start_.notify_all();
  Work();
  // Every helper checks in for this batch, so none can still be reading task_ afterwards.
  std::unique_lock lock(mutex_);
  finished_.wait(lock, [&] { return done_ == helpers_.size(); });
}

void ThreadTeam::Work() {
  for (int i = next_++; i < count_; i = next_++) (*task_)(i);
}

void ThreadTeam::Help() {
  std::uint64_t seen = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    start_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    lock.unlock();
    Work();
    lock.lock();
    if (++done_ == helpers_.size()) finished_.notify_one();
  }
}

}  // namespace jp
