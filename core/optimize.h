// The one entry point of the core: optimize(instance, params) -> a plan or a Status.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>

#include "core/model/instance.h"
#include "core/model/solution.h"
#include "core/model/status.h"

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
  // Jampack only: how many further unit orders to try after the paper's single pass, keeping the
  // plan with the fewest bins (core/jampack_search.h). -1: automatic (AutoSearchOrders: about
  // kAutoSearchPlacements unit placements in all, at most kAutoSearchOrders orders, none for
  // orders above kAutoSearchMaxUnits units); 0: the paper's pass alone.
  // Deterministic for a given seed; stops early at the volume lower bound or the time budget
  // (then the best plan so far is returned).
  int search_orders = -1;
  std::uint64_t seed = 1;
};

inline constexpr int kAutoSearchOrders = 1000;
inline constexpr std::int64_t kAutoSearchPlacements = 50'000;
inline constexpr std::int64_t kAutoSearchMaxUnits = 500;
inline int AutoSearchOrders(std::int64_t units) {
  if (units <= 0 || units > kAutoSearchMaxUnits) return 0;
  return static_cast<int>(std::min<std::int64_t>(kAutoSearchOrders, kAutoSearchPlacements / units));
}

Result<Solution> Optimize(const Instance& instance, const Params& params);

}  // namespace jp
