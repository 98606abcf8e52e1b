// The one entry point of the core: optimize(instance, params) -> a plan or a Status.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>

#include "core/instance.h"
#include "core/solution.h"
#include "core/status.h"

namespace jp {

enum class Planner {
  kJampack,  // internal corner points (Agarwal et al., Algorithms 1 and 2)
  kEpFfd,    // extreme points, first-fit decreasing (Crainic, Perboli, Tadei 2008)
};

struct Params {
  Planner planner = Planner::kJampack;
  // Wall-clock budget; zero means unlimited. Exceeding it returns kDeadlineExceeded.
  std::chrono::milliseconds time_budget{0};
  // Called as units are placed; returning false cancels (kCancelled). May be empty.
  std::function<bool(std::int64_t placed, std::int64_t total)> progress;
};

Result<Solution> Optimize(const Instance& instance, const Params& params);

}  // namespace jp
