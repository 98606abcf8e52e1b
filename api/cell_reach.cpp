#include "api/cell_reach.h"

#include <cmath>
#include <utility>

#include "executor/kinematics/opw.h"

namespace jp::api {

bool CellReaches(const exec::Cell& cell, double metres_per_tick, const Box& placement) {
  const double cx = 0.5 * static_cast<double>(placement.lo.x + placement.hi.x) * metres_per_tick;
  const double cy = 0.5 * static_cast<double>(placement.lo.y + placement.hi.y) * metres_per_tick;
  const double top = static_cast<double>(placement.hi.z) * metres_per_tick;
  // Tool frame in the bin frame: z down (a top grasp), x along the bin's x.
  Eigen::Isometry3d tool_in_bin = Eigen::Isometry3d::Identity();
  tool_in_bin.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).matrix();
  const Eigen::Isometry3d world_to_base = cell.base.inverse();
  const Eigen::Isometry3d tool_to_flange = cell.tool.inverse();
  exec::Joints previous = cell.home;
  for (double above : {0.0, cell.approach_height, cell.safe_height}) {
    tool_in_bin.translation() = Eigen::Vector3d(cx, cy, top + above);
    const Eigen::Isometry3d flange = world_to_base * cell.bin * tool_in_bin * tool_to_flange;
    std::optional<exec::Joints> q =
        exec::NearestSolution(cell.kinematics, cell.limits, flange, previous);
    if (!q) return false;
    previous = *q;  // the approach continues from the placement's configuration
  }
  return true;
}

PlacementPredicate ReachPredicate(exec::Cell cell, double metres_per_tick) {
  return [cell = std::move(cell), metres_per_tick](int, const Box& placement) {
    return CellReaches(cell, metres_per_tick, placement);
  };
}

std::string OutOfReachReason(const std::string& cell_name) {
  return "out of reach of cell " + cell_name +
         ": no position in an empty bin the arm reaches within its joint limits (tool down at "
         "the top centre, at the approach and the safe height above it)";
}

}  // namespace jp::api
