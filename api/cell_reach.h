// options.cell: the placement predicate (Params::accept_placement) of a robot cell's reach, built
// from the executor's kinematics and collision model, so the core's planners skip positions the
// arm cannot reach or the gripper cannot approach from above.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "core/optimize.h"
#include "executor/cell/cell.h"

namespace jp::api {

// Straight-down descent from approach_height to the placement: IK and collision samples at
// most this far apart (m), both ends included.
inline constexpr double kReachDescentStep = 0.02;

// True if, for one of the two tool yaws a top grasp of the placed box allows (the tool's x along
// the box's x, which the plan keeps along the bin's x: the bin frame's yaw or that plus a half
// turn, the executor's two), the cell's arm reaches within its joint limits (NearestSolution,
// from home, then each pose from the previous) the tool pointing down at the top-face centre of
// `placement` (plan ticks in the bin frame, `metres_per_tick`), every kReachDescentStep up to
// approach_height above it, and safe_height above it; and the arm, the tool and the carried box
// at every descent sample hit neither the bin (its deck, floor and walls, `bin_size` ticks) nor
// the `placed` boxes (the executor's FCL model, exec::CollisionWorld, as at its place stage:
// unpadded, exact contact allowed, what the box is set down on not an obstacle).
bool CellReaches(const exec::Cell& cell, double metres_per_tick, const Dims& bin_size,
                 const Box& placement, std::span<const Box> placed = {});

// The predicate for Params::accept_placement (the same test for every bin: each bin of a plan
// stands, in turn, where the cell's bin frame is).
PlacementPredicate ReachPredicate(exec::Cell cell, double metres_per_tick, const Dims& bin_size);

// The reason unpacked units carry when the cell reaches no spot of an empty bin for them.
std::string OutOfReachReason(const std::string& cell_name);

}  // namespace jp::api
