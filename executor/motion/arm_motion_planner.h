// The real motion planner: per stage, the analytic IK's branch nearest the previous
// configuration, a straight joint-space edge when its swept samples are collision-free (FCL:
// the arm's links as capsules, the carried box, bin walls, placed boxes), otherwise OMPL
// RRT-Connect with shortcutting; every edge timed within the cell's speed and acceleration
// limits (trajectory.h), consecutive stages blended without stopping where the blended sweep is
// free (docs/executor.md, "Blending"). FCL and OMPL headers stay in the .cpp files.
#pragma once

#include <cstdint>
#include <memory>

#include "executor/motion/motion_planner.h"

namespace jp::exec {

struct ArmMotionParams {
  double collision_step = 0.02;  // rad: max joint change between swept collision samples
  double rrt_seconds = 2.0;      // budget per RRT-Connect query (wall, an upper stop)
  std::uint64_t seed = 1;        // RRT sampling, so a run can be repeated (see the .cpp)
  // Free-space moves pad the arm, tool and carried box by this (m), covering what moves between
  // swept samples (their step is also capped at padding / reach there).
  double padding = 0.02;
  // Straight Cartesian moves: knots (IK of interpolated poses) at most cartesian_step apart (m),
  // halved until the joint-space line between knots stays within cartesian_tolerance (m, tool
  // point plus tilt times the box's half diagonal) of the straight line.
  double cartesian_step = 1.0;
  double cartesian_tolerance = 0.0009;  // near contact: below the 1 mm obstacle clearance
  // The rest of the vertical moves (lift and retreat above approach_height, the approach down
  // to it) run padded, so they may stray further from the line (m).
  double free_tolerance = 0.02;
  // false: transfers at the safe heights (the box's base Cell::safe_height above the highest
  // obstacle on each side). true: as low as gives a free direct transfer edge (lift, arrival
  // and retreat heights tried from just clear of neighbours up to the safe heights).
  bool lower_transfers = false;
  // true: the free-space stages run as blended paths without stopping at their knots (pick:
  // to the pre-grasp and down; lift, transfer and the approach above the neighbours; the
  // retreat), each chain's sampled sweep collision-checked, rest to rest where that collides.
  // false: rest to rest at every knot (the earlier behaviour, for comparison).
  bool blend = true;
  // A retreat from a released box (MoveRequest::retreat_first, PlanRetreat) lifts the empty
  // cup safe_height above the highest obstacle plus this (m): 0 keeps the transfer's
  // clearance under the lowest thing the arm moves; the height of the tallest box keeps the
  // cup as high as if it still carried one (a comparison in cycle_bench).
  double retreat_extra = 0;
};

std::unique_ptr<MotionPlanner> MakeArmMotionPlanner(const ArmMotionParams& params = {});

}  // namespace jp::exec
