#include "core/parallel.h"

#include <atomic>
#include <thread>
#include <vector>

namespace jp {

void ParallelFor(int threads, int count, const std::function<void(int)>& task) {
  if (threads <= 1 || count <= 1) {
    for (int i = 0; i < count; ++i) task(i);
    return;
  }
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i = next++; i < count; i = next++) task(i);
  };
  std::vector<std::thread> helpers;
  const int extra = std::min(threads, count) - 1;
  helpers.reserve(extra);
  for (int t = 0; t < extra; ++t) helpers.emplace_back(work);
  work();
  for (std::thread& t : helpers) t.join();
}

}  // namespace jp
