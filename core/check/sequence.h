// The paper's placement planner: a DAG in which an item comes after the items below it and the
// items it is pushed against (-x and -y neighbours), ordered topologically.
#pragma once

#include <vector>

#include "core/model/solution.h"

namespace jp {

// Returns a permutation of indices into `placements`: the order in which a robot places them.
// Falls back to vertical edges only if the side edges make a cycle, so the result is always
// buildable from above.
std::vector<int> PlacementOrder(const std::vector<Placement>& placements);

// True if, when each item is placed (in `sequence` order), no earlier item lies in the vertical
// prism above its footprint.
bool IsTopDownBuildable(const std::vector<Placement>& placements);

}  // namespace jp
