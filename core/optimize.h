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

// Every planner has an entry in the registry (core/planners/registry.h), which gives its name.
enum class Planner {
  kJampack,  // internal corner points (Agarwal et al., Algorithms 1 and 2)
  kEpFfd,    // extreme points, first-fit decreasing (Crainic, Perboli, Tadei 2008)
  kAuto,     // the offline multi-bin planners in turn, best plan by PlanObjective
};

// Jampack's own parameters.
struct JampackParams {
  // How many further unit orders to try after the paper's single pass, keeping the plan with the
  // fewest bins (core/planners/jampack/jampack_search.h). -1: automatic (AutoSearchOrders: about
  // kAutoSearchPlacements unit placements in all, at most kAutoSearchOrders orders, none for
  // orders above kAutoSearchMaxUnits units); 0: the paper's pass alone.
  // Deterministic for a given seed; stops early at the volume lower bound, the work budget or
  // the time budget (then the best plan so far is returned).
  int search_orders = -1;
  std::uint64_t seed = 1;
};

// EP-FFD has no parameters yet; the struct is its place for them.
struct EpFfdParams {};

struct Params {
  Planner planner = Planner::kJampack;
  // Wall-clock budget, the one wall-clock knob; zero means unlimited. When it runs out the best
  // complete plan so far is returned; kDeadlineExceeded only if there is none yet.
  std::chrono::milliseconds time_budget{0};
  // Called as units are placed; returning false cancels (kCancelled). May be empty.
  std::function<bool(std::int64_t placed, std::int64_t total)> progress;
  // Deterministic work budget: at most this many complete candidate plans in all (each
  // planner's first pass always runs and counts); 0: each planner's own limit. Tests use this
  // rather than time so that plans stay the same for a seed.
  std::int64_t max_candidates = 0;
  // Threads the core may use for candidate plans (exactly this many while it searches, the
  // calling thread included; it starts none when 1). The plan does not depend on it.
  int threads = 1;
  // Receives each complete plan that is strictly better by PlanObjective than the ones it
  // received before, on the calling thread (sequence and support as in the final result). May
  // be empty.
  std::function<void(const Solution&)> new_solution;
  JampackParams jampack;
  EpFfdParams ep_ffd;
};

inline constexpr int kAutoSearchOrders = 1000;
inline constexpr std::int64_t kAutoSearchPlacements = 50'000;
inline constexpr std::int64_t kAutoSearchMaxUnits = 500;
inline int AutoSearchOrders(std::int64_t units) {
  if (units <= 0 || units > kAutoSearchMaxUnits) return 0;
  return static_cast<int>(std::min<std::int64_t>(kAutoSearchOrders, kAutoSearchPlacements / units));
}

// The objective `auto` keeps the best plan by, lexicographically: fewest bins, then the highest
// utilization of all bins but the last (the packed volume there), then (once it exists) the
// stability score.
struct PlanObjective {
  std::size_t bins = 0;
  Volume volume_but_last = 0;
  bool BetterThan(const PlanObjective& o) const {
    return bins < o.bins || (bins == o.bins && volume_but_last > o.volume_but_last);
  }
};
PlanObjective ObjectiveOf(const std::vector<PackedBin>& bins);

Result<Solution> Optimize(const Instance& instance, const Params& params);

}  // namespace jp
