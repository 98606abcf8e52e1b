#include "core/parallel.h"

#include <gtest/gtest.h>

#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace jp {
namespace {

TEST(ParallelFor, RunsEveryTaskOnceOnAtMostTheGivenThreads) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<int> runs(50, 0);
    std::mutex mutex;
    std::set<std::thread::id> used;
    ParallelFor(threads, static_cast<int>(runs.size()), [&](int k) {
      std::lock_guard lock(mutex);
      ++runs[k];
      used.insert(std::this_thread::get_id());
    });
    for (int r : runs) EXPECT_EQ(r, 1);
    EXPECT_LE(static_cast<int>(used.size()), threads);
    if (threads == 1) EXPECT_EQ(*used.begin(), std::this_thread::get_id());
  }
}

TEST(ParallelFor, StartsNoThreadForOneTask) {
  std::thread::id ran_on;
  ParallelFor(4, 1, [&](int) { ran_on = std::this_thread::get_id(); });
  EXPECT_EQ(ran_on, std::this_thread::get_id());
}

}  // namespace
}  // namespace jp
