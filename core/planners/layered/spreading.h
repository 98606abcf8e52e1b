// The paper's spreading step (Demisse et al., Section III-B, Fig. 2b): rectangles inserted at the
// most upper-left place leave the free space at the right and bottom edges; spreading
// distributes it over the layer, each row's columns over the width and the rows over the height.
//
// What it guarantees (tests/core/planners/layered/spreading_test.cpp), for a GuillotineTree:
// - no two rectangles overlap and all stay inside the tree's area (each row keeps its band of
//   the height, each column its slot in the row, and moves as a block);
// - a row of two or more columns spans the whole width: its first column touches the left edge,
//   its last the right edge, and the gaps between its columns are equal (to a tick);
// - with two or more rows, the first row touches the top edge, the last the bottom edge, and the
//   gaps between rows are equal (to a tick).
// So a layer's outer boxes stand on the pallet's edges, and the layer above, which usually
// reaches those edges, has its edge boxes resting on boxes, not on nothing. It does not
// guarantee that every box of the layer above is supported by min_support: the planner checks
// every placement (pallet_stack.h) and leaves a box that fails to the later stages.
#pragma once

#include <vector>

#include "core/planners/layered/guillotine.h"

namespace jp::layered {

// The placed rectangles after spreading, index for index with tree.placed().
std::vector<Rect> Spread(const GuillotineTree& tree);

}  // namespace jp::layered
