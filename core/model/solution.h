// A packing plan in ticks: which unit goes where, in which orientation, in which order.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/model/geometry.h"

namespace jp {

struct Placement {
  int item = 0;           // index into Instance::items()
  std::int64_t unit = 0;  // 0 .. quantity-1 within that item type
  Point position;         // back-left-bottom corner
  Dims size{};            // extents as placed (a permutation of the item's size)
  int sequence = 0;       // placement order within the bin, 0-based
  double support = 1.0;   // fraction of the base resting on the floor or on tops
  // From the bin's final geometry (core/stability/load_path.h): the signed distance, in ticks,
  // from the resultant of the unit's weight and its load to the edge of the convex hull of its
  // contact region (> 0 inside), and the load resting on its top, kg.
  double com_margin = 0;
  double load = 0;
  // Shaped items: the index of the pose (ItemType::shape->poses) placed; `size` is then that
  // pose's voxel bounding box. Last, so that aggregate initialisers keep their meaning.
  int pose = 0;
};

struct PackedBin {
  std::vector<Placement> placements;
  std::array<double, 3> cog{};  // combined centre of gravity, ticks (0s for an empty bin)
};

// What the stability checks cost while planning (equilibrium LPs), for the plan's report.
struct StabilityStats {
  std::int64_t lp_solves = 0;
  double lp_seconds = 0;
};

// What an item-at-a-time plan's arrival decisions cost (Planner::kQuasiOnline; zeros for the
// others): Propose calls, those taken by the oracle alone, oracle plans built, wall times.
struct DecisionStats {
  std::int64_t decisions = 0;
  std::int64_t fallbacks = 0;
  std::int64_t planner_calls = 0;
  double max_ms = 0;
  double total_ms = 0;
};

struct Unpacked {
  int item = 0;
  std::int64_t quantity = 0;
  std::string reason;
};

struct Solution {
  std::vector<PackedBin> bins;
  std::vector<Unpacked> unpacked;
  std::int64_t volume_lower_bound = 0;  // ceil(volume of packable units / bin volume)
  bool top_down_buildable = true;       // every bin's sequence passes the prism test
  StabilityStats stability_stats;
  // Which of its variants a planner that tries several returned (layered); "" for the others.
  std::string variant;
  DecisionStats decision_stats;
};

// Derived figures, computed on demand rather than stored.
Volume PackedVolume(const PackedBin& bin);
// ceil(volume / bin volume): no plan needs fewer bins.
std::int64_t VolumeLowerBound(Volume volume, const Dims& bin_size);
double BinUtilization(const Solution& s, std::size_t bin, const Dims& bin_size);
double TotalUtilization(const Solution& s, const Dims& bin_size);

}  // namespace jp
