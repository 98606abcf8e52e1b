// One placement by heightmap minimization (thesis 002, §2-3-4 and Algorithm 5, packOneItem):
// every grid position (x, y) and allowed orientation, Z from Eq. B-1, scored by Eq. 3-7; the N
// lowest scores are checked in turn with the order's stability filter, the first that passes is
// the placement. Algorithm 6's fallback: orientations are tried in sets, upright first.
#pragma once

#include <chrono>
#include <optional>
#include <span>
#include <vector>

#include "core/model/instance.h"
#include "core/planners/heightmap/height_grid.h"
#include "core/planners/heightmap/score.h"
#include "core/planners/planner.h"
#include "core/space/bin_contents.h"
#include "core/stability/stability_model.h"

namespace jp {

// One open bin: its heightmap, its boxes (exact support, the collision guard) and its filter.
// With a planning buffer (PackingOptions::buffer) the grid and the collision guard hold each
// box's reservation (ReservationOf), support and the filter its real box.
struct HeightmapBin {
  HeightGrid grid;
  BinContents contents;
  BinStability stability;
  double buffer = 0;
};
HeightmapBin NewHeightmapBin(const BinType& bin, Length resolution,
                             const StabilityContext* stability, double buffer = 0);
// `box` is the real box; its reservation is derived from bin.buffer.
void PlaceInHeightmapBin(HeightmapBin& bin, const Box& box, int item, double weight);
// The reservation of real `box` in `bin` (the box itself without a buffer).
Box ReservationIn(const HeightmapBin& bin, const Box& box);

struct HeightmapRules {
  HeightmapWeights weights;
  int candidates = 100;  // N: the lowest scores checked by the filter (Table 3-1)
  double min_support = 0;
  double max_weight = 0;  // the bin's
};

// Algorithm 6 for a cuboid: the first set keeps the item's given vertical extent (its yaw turns,
// the planar-stable orientations of O_i); the second is every allowed orientation (the sets
// turned by t_r, t_p in steps of pi/2), tried only when the first places nothing. The second is
// empty when the rotation rule allows no tipping.
std::vector<std::vector<Dims>> OrientationSets(const ItemType& item);

// packOneItem: the best placement of one unit of `item` (an index into the instance, for the
// filter) with the given orientations, or nullopt. Candidates below min_support are dropped
// before ranking (the cheap part of the check); the N best are then asked to the filter. With a
// buffer the grid positions are the reservation's; the returned placement is the real box's.
std::optional<PlacementCandidate> PackOneItem(const HeightmapBin& bin,
                                              std::span<const Dims> orientations, int item,
                                              double weight, const HeightmapRules& rules);
// Algorithm 6 per unit: each orientation set in turn until one places it.
std::optional<PlacementCandidate> PackWithFallback(const HeightmapBin& bin,
                                                   const std::vector<std::vector<Dims>>& sets,
                                                   int item, double weight,
                                                   const HeightmapRules& rules);

// The same two with a wall deadline checked inside the position scan (once per grid row), so a
// caller's time budget holds within one placement: past it the search stops and sets
// `out_of_time` (the result is then nullopt, which says nothing about whether the unit fits).
std::optional<PlacementCandidate> PackOneItem(const HeightmapBin& bin,
                                              std::span<const Dims> orientations, int item,
                                              double weight, const HeightmapRules& rules,
                                              std::chrono::steady_clock::time_point deadline,
                                              bool& out_of_time);
std::optional<PlacementCandidate> PackWithFallback(
    const HeightmapBin& bin, const std::vector<std::vector<Dims>>& sets, int item, double weight,
    const HeightmapRules& rules, std::chrono::steady_clock::time_point deadline, bool& out_of_time);

}  // namespace jp
