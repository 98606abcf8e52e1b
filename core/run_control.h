// Time budget and cancellation for a planner run, polled between placements.
#pragma once

#include <chrono>
#include <cstdint>

#include "core/optimize.h"

namespace jp {

class RunControl {
 public:
  RunControl(const Params& params, std::int64_t total_units);
  // Call after each placed unit; non-OK means stop now (cancelled or out of time).
  Status Tick(std::int64_t placed);
  // Like Tick, but always asks the progress callback (for loops whose steps are slow, such as
  // whole planner passes in a search).
  Status Poll(std::int64_t placed);

 private:
  const Params& params_;
  std::int64_t total_;
  std::chrono::steady_clock::time_point deadline_;
  bool has_deadline_;
  std::int64_t next_report_ = 0;
};

}  // namespace jp
