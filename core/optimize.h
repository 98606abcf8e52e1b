// The one entry point of the core: optimize(instance, params) -> a plan or a Status.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "core/model/geometry.h"
#include "core/model/instance.h"
#include "core/model/solution.h"
#include "core/model/status.h"

namespace jp {

// Every planner has an entry in the registry (core/planners/registry.h), which gives its name.
enum class Planner {
  kJampack,      // internal corner points (Agarwal et al., Algorithms 1 and 2)
  kEpFfd,        // extreme points, first-fit decreasing (Crainic, Perboli, Tadei 2008)
  kLayered,      // same-height layers for pallets (Demisse et al., VMAC 2012), variants by score
  kHeightmap,    // heightmap minimization, one bin open at a time (thesis 002, §2-3-4, Alg. 6)
  kQuasiOnline,  // the policy tree over arrival orders, oracle kHeightmap (thesis 002, App. A)
  kAuto,         // the offline multi-bin planners in turn, best plan by PlanObjective
};

// How much improvement search a plan gets (options.quality): deterministic work budgets in
// decoder placements (one unit placed in one candidate plan), calibrated to about 50 ms, 1 s and
// 10 s of wall time per order on 2 threads of the reference machine (docs/benchmarks.md), with
// that wall time as the search's upper stop (after the first plan, which always completes).
enum class Quality { kFast, kBalanced, kBest };
struct QualityBudget {
  std::int64_t placements;
  std::chrono::milliseconds wall;
};
QualityBudget BudgetOf(Quality quality);

// Jampack's own parameters.
struct JampackParams {
  // How many candidate decodes the improvement search (a BRKGA over unit order and orientation
  // preference, core/planners/jampack/jampack_search.h) may run after the paper's single pass.
  // -1: automatic (AutoSearchOrders: BudgetOf(quality)'s placements over the units, and its wall
  // time as a stop); 0: the paper's pass alone.
  // Deterministic for a given seed and thread count; stops early at the volume lower bound, the
  // work budget or the time budget (then the best plan so far is returned).
  int search_orders = -1;
  std::uint64_t seed = 1;
  // The automatic search's budget (search_orders -1): BudgetOf(quality). With a search
  // (search_orders != 0) EP-FFD's plan is a candidate too, at kBalanced and kBest always (never
  // more bins than EP-FFD), at kFast only when the search runs at all.
  Quality quality = Quality::kFast;
  // Non-zero: the search runs for exactly this wall time after the first plan (no work budget;
  // options.time_budget_ms), instead of the quality's budget; EP-FFD's plan is a candidate.
  std::chrono::milliseconds search_time{0};
};
inline constexpr std::int64_t kMaxSearchTimeMs = 600'000;  // the api's bound (README "Limits")

// EP-FFD has no parameters yet; the struct is its place for them.
struct EpFfdParams {};

// The layered palletizer's variant families (core/planners/layered/variants.h), bits of
// LayeredParams::variants; each family set multiplies the variants tried.
enum LayeredVariantFamily : std::uint32_t {
  kLayeredSortArea = 1u << 0,        // sort a layer's articles by base area
  kLayeredSortLongest = 1u << 1,     // ... by longest side
  kLayeredSortWeight = 1u << 2,      // ... by weight
  kLayeredRotateArticles = 1u << 3,  // also try each article turned 90 degrees first
  kLayeredRotatePallet = 1u << 4,    // also build on the pallet turned 90, 180, 270 degrees
  kLayeredSplitPallet = 1u << 5,     // also build on pallet halves and quarters, joined
  kLayeredJampackRest = 1u << 6,     // also give everything above the full layers to Jampack
  kLayeredHeavyCentre = 1u << 7,     // also move heavy articles toward each layer's centre
  kLayeredUnspread = 1u << 8,        // also try layers without the spreading step
  kLayeredCrossLayers = 1u << 9,     // also turn every other full layer a further 90 degrees
  kLayeredCentreRest = 1u << 10,     // also centre the incomplete and mixed layers on the deck
  kLayeredUseOverhang = 1u << 11,    // pallets with overhang: also lay layers over it
};
inline constexpr std::uint32_t kLayeredAllFamilies = (1u << 12) - 1;
inline constexpr double kMaxLayeredHeightToleranceMm = 1000;  // the api's bound (README)

// The layered planner's parameters (core/planners/layered/, docs/planners.md).
struct LayeredParams {
  Length height_tolerance = 0;  // ticks: articles within this of a group's tallest share a layer
  double layer_fill = 0.7;      // a layer is full when its bases cover this share of the deck
  std::uint32_t variants = kLayeredAllFamilies;  // LayeredVariantFamily bits
  bool whole_order_jampack = true;               // also try Jampack (its search) on the whole order
};

// The heightmap planner's parameters (core/planners/heightmap/, docs/planners.md).
inline constexpr int kMaxHeightmapCandidates = 10'000;  // the api's bounds (README "Limits")
inline constexpr double kMaxHeightmapWeight = 1'000;
inline constexpr double kMaxHeightmapResolutionMm = 1'000;
struct HeightmapParams {
  Length resolution = 0;  // ticks per grid cell; 0: automatic (AutoResolution, height_grid.h)
  int candidates = 100;   // N: the lowest-scoring placements checked for stability (Table 3-1)
  double c = 1;           // Eq. 2-3's weight of X + Y (Table 3-1)
  double beta = 10;       // Eq. 3-7's weight of the supported share of the base
};

// The quasi-online policy's parameters (core/planners/quasi_online/, docs/planners.md); its
// oracle is the heightmap planner, with Params::heightmap.
inline constexpr int kMaxQuasiOnlineLookahead = 10;  // the api's bounds (README "Limits")
inline constexpr std::int64_t kMaxDecisionBudgetMs = 60'000;
inline constexpr int kMaxWindowUnits = 10'000;
struct QuasiOnlineParams {
  int lookahead = 1;  // k: how many next arrivals are known at each decision
  // Per arrival decision; when the policy tree cannot be searched in it, the oracle's best
  // placement is taken (counted in QuasiOnlineStats::fallbacks).
  std::chrono::milliseconds decision_budget{100};
  // Sliding window (thesis §3-4): at most this many units in a bin before it is closed and the
  // next opened; 0: no limit (a bin closes when the next unit fits it nowhere).
  int window_units = 0;
};

// A candidate filter on placements (reachability of a robot cell, issue 11): `bin` is the plan's
// bin index, `placement` the real box in the bin's ticks, `placed` the real boxes already in
// that bin (what an arm bringing the box from above must not hit). Opaque to the core (no
// kinematics here). It may be called from several threads at once when Params::threads > 1.
using PlacementPredicate =
    std::function<bool(int bin, const Box& placement, std::span<const Box> placed)>;

// The planners that consult Params::accept_placement (the first-fit family and `auto`, which
// runs only them then); Optimize refuses the others (kInvalidArgument) for an order that needs
// it. Every planner honours PackingOptions::buffer for cuboid items (not yet with a cog_window
// or items with a shape: kInvalidArgument).
bool ConsultsPlacementPredicate(Planner planner);

// What a plan optimises (options.objective).
enum class Objective {
  kMinBins,    // every unit, in as few bins as may be (the default)
  kMaxVolume,  // container loading: the most volume into ONE bin, the rest reported unpacked
};
// The planners that offer Objective::kMaxVolume (core/planners/max_volume/max_volume.h decodes
// with their single-bin pass); Optimize refuses the others (kInvalidArgument).
bool SupportsMaxVolume(Planner planner);
inline constexpr const char* kLeftOutOfOneBin =
    "left out: no room in the one bin (objective max_volume)";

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
  LayeredParams layered;
  HeightmapParams heightmap;
  QuasiOnlineParams quasi_online;
  // Consulted for every candidate position before it is accepted (a rejected candidate: the
  // next one, as any failed fit test); empty: every candidate passes. Units no empty bin accepts
  // anywhere are reported unpacked with `placement_rejected_reason`. Only the first-fit family
  // (jampack, ep-ffd, auto) consults it; the others refuse a non-empty one.
  PlacementPredicate accept_placement;
  std::string placement_rejected_reason = "no candidate position passes the placement predicate";
  Objective objective = Objective::kMinBins;
};

// The automatic search's decodes (complete candidate passes) for an order of `units` units:
// the quality's placement budget over the units; none below two passes' worth.
inline int AutoSearchOrders(std::int64_t units, Quality quality = Quality::kFast) {
  if (units <= 0) return 0;
  const std::int64_t orders = BudgetOf(quality).placements / units;
  return orders < 2 ? 0 : static_cast<int>(std::min<std::int64_t>(orders, 1'000'000'000));
}

// The objective `auto` keeps the best plan by, lexicographically: fewest bins, then the highest
// utilization of all bins but the last (the packed volume there), then (once it exists) the
// stability score; last the packed volume in all (max_volume's plans of one bin).
struct PlanObjective {
  std::size_t bins = 0;
  Volume volume_but_last = 0;
  Volume volume = 0;
  bool BetterThan(const PlanObjective& o) const {
    if (bins != o.bins) return bins < o.bins;
    if (volume_but_last != o.volume_but_last) return volume_but_last > o.volume_but_last;
    return volume > o.volume;
  }
};
PlanObjective ObjectiveOf(const std::vector<PackedBin>& bins);

Result<Solution> Optimize(const Instance& instance, const Params& params);

}  // namespace jp
