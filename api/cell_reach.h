// options.cell: the placement predicate (Params::accept_placement) of a robot cell's reach, built
// from the executor's kinematics, so the core's planners skip positions the arm cannot reach.
#pragma once

#include <optional>
#include <string>

#include "core/optimize.h"
#include "executor/cell/cell.h"

namespace jp::api {

// True if the cell's arm reaches, within its joint limits (NearestSolution from home), the tool
// pointing down (its z axis along the bin's -z, its x along the bin's x) at the top-face centre
// of `placement` (plan ticks in the bin frame, `metres_per_tick`), at approach_height above it
// and at safe_height above it.
bool CellReaches(const exec::Cell& cell, double metres_per_tick, const Box& placement);

// The predicate for Params::accept_placement (the same test for every bin: each bin of a plan
// stands, in turn, where the cell's bin frame is).
PlacementPredicate ReachPredicate(exec::Cell cell, double metres_per_tick);

// The reason unpacked units carry when the cell reaches no spot of an empty bin for them.
std::string OutOfReachReason(const std::string& cell_name);

}  // namespace jp::api
