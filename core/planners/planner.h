// Internal interface between Optimize() and the planners. Not part of the public core API.
#pragma once

#include <cstdint>
#include <vector>

#include "core/model/instance.h"
#include "core/model/solution.h"
#include "core/run_control.h"

namespace jp {

class StabilityContext;

// One physical unit of an item type.
struct Unit {
  int item = 0;
  std::int64_t unit = 0;
};

// Where a planner would put a unit: corner, extents as placed, supported fraction of the base.
struct PlacementCandidate {
  Point at;
  Dims size;
  double support;
};

// Every unit here fits an empty bin (size and weight); the planner must place all of them and
// return bins whose placements carry position, size and support (sequence is set afterwards).
// Each offers its complete plans to `control` (RunControl::Offer) and counts them. Every
// candidate placement passes `stability`'s filter (core/stability/stability_model.h); in strict
// mode each bin's placements are returned in placement order, a top-down buildable sequence.
Result<std::vector<PackedBin>> PackJampack(const Instance& instance, const std::vector<Unit>& units,
                                           const StabilityContext& stability, RunControl& control,
                                           const JampackParams& params);
Result<std::vector<PackedBin>> PackEpFfd(const Instance& instance, const std::vector<Unit>& units,
                                         const StabilityContext& stability, RunControl& control,
                                         const EpFfdParams& params);
// Planner::kLayered: same-height layers, variants in parallel, best by the pallet score
// (core/planners/layered/layered.cpp). Uses the threads and time budget of `control`.
Result<std::vector<PackedBin>> PackLayered(const Instance& instance, const std::vector<Unit>& units,
                                           const StabilityContext& stability, RunControl& control,
                                           const LayeredParams& params);
// Planner::kHeightmap: heightmap minimization, one bin open at a time, Algorithm 6's fallback
// orientations (core/planners/heightmap/heightmap.cpp).
Result<std::vector<PackedBin>> PackHeightmap(const Instance& instance,
                                             const std::vector<Unit>& units,
                                             const StabilityContext& stability, RunControl& control,
                                             const HeightmapParams& params);
// Planner::kAuto: every registered planner that joins `auto`, best plan by PlanObjective.
Result<std::vector<PackedBin>> PackAuto(const Instance& instance, const std::vector<Unit>& units,
                                        const StabilityContext& stability, RunControl& control,
                                        const Params& params);

// Jampack's order: non-increasing base area, ties by non-decreasing height (stable); then
// KeepPickClassOrder.
void SortByBaseAreaThenHeight(const Instance& instance, std::vector<Unit>& units);
// When any unit has a pick class: a stable sort by pick class, 1 first and 5 last, unclassed
// units (0) before class 1 (they are exempt from the class rule; coming first they go low, as
// the large cartons an order sorts first usually should). Otherwise nothing changes.
void KeepPickClassOrder(const Instance& instance, std::vector<Unit>& units);

}  // namespace jp
