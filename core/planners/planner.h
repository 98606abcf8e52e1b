// Internal interface between Optimize() and the planners. Not part of the public core API.
#pragma once

#include <cstdint>
#include <vector>

#include "core/model/instance.h"
#include "core/run_control.h"
#include "core/model/solution.h"

namespace jp {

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
Result<std::vector<PackedBin>> PackJampack(const Instance& instance, const std::vector<Unit>& units,
                                           RunControl& control, int search_orders, std::uint64_t seed);
Result<std::vector<PackedBin>> PackEpFfd(const Instance& instance, const std::vector<Unit>& units,
                                         RunControl& control);

// Jampack's order: non-increasing base area, ties by non-decreasing height (stable).
void SortByBaseAreaThenHeight(const Instance& instance, std::vector<Unit>& units);

}  // namespace jp
