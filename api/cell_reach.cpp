#include "api/cell_reach.h"

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "executor/kinematics/opw.h"
#include "executor/motion/collision_world.h"

namespace jp::api {

namespace {

constexpr double kPi = 3.14159265358979323846;

exec::BoxPose PoseOf(const Box& box, double metres_per_tick) {
  return {0.5 * static_cast<double>(box.lo.x + box.hi.x) * metres_per_tick,
          0.5 * static_cast<double>(box.lo.y + box.hi.y) * metres_per_tick,
          static_cast<double>(box.lo.z) * metres_per_tick, 0};
}

std::array<double, 3> SizeOf(const Box& box, double metres_per_tick) {
  return {static_cast<double>(box.hi.x - box.lo.x) * metres_per_tick,
          static_cast<double>(box.hi.y - box.lo.y) * metres_per_tick,
          static_cast<double>(box.hi.z - box.lo.z) * metres_per_tick};
}

// The heights above the top face the descent is sampled at, from the placement (0) up to
// approach_height, then safe_height.
std::vector<double> Heights(const exec::Cell& cell) {
  std::vector<double> out{0.0};
  const int steps = static_cast<int>(std::ceil(cell.approach_height / kReachDescentStep - 1e-9));
  for (int k = 1; k <= steps; ++k) out.push_back(cell.approach_height * k / steps);
  out.push_back(cell.safe_height);
  return out;
}

}  // namespace

bool CellReaches(const exec::Cell& cell, double metres_per_tick, const Dims& bin_size,
                 const Box& placement, std::span<const Box> placed) {
  const exec::BoxPose to = PoseOf(placement, metres_per_tick);
  const std::array<double, 3> size = SizeOf(placement, metres_per_tick);
  const double top = to.z + size[2];
  const Eigen::Isometry3d world_to_base = cell.base.inverse();
  const Eigen::Isometry3d tool_to_flange = cell.tool.inverse();
  const std::vector<double> heights = Heights(cell);
  const std::size_t descent = heights.size() - 1;  // the samples below the safe height

  // The collision model (costly: FCL objects for every placed box) only for a yaw the arm
  // reaches, and only when something could be hit: boxes placed or bin walls.
  std::unique_ptr<exec::CollisionWorld> world;
  auto descent_free = [&](const std::vector<exec::Joints>& samples) {
    if (placed.empty() && !cell.bin_walls) return true;
    if (!world) {
      exec::Scene scene;
      for (int axis = 0; axis < 3; ++axis) scene.bin_size[axis] = bin_size[axis] * metres_per_tick;
      for (const Box& b : placed) {
        scene.placed.push_back({SizeOf(b, metres_per_tick), PoseOf(b, metres_per_tick)});
      }
      world = std::make_unique<exec::CollisionWorld>(cell, scene, size, std::nullopt, to, 0.0);
    }
    const exec::CollisionContext placing{.carrying = true, .place_stage = true, .padded = false};
    for (const exec::Joints& q : samples) {
      if (!world->Free(q, placing)) return false;
    }
    return true;
  };

  for (double yaw : {0.0, kPi}) {
    // Tool frame in the bin frame: z down (a top grasp), x along the box's x turned by `yaw`.
    Eigen::Isometry3d tool_in_bin = Eigen::Isometry3d::Identity();
    tool_in_bin.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))
                               .matrix();
    exec::Joints previous = cell.home;
    std::vector<exec::Joints> configurations;
    for (double above : heights) {
      tool_in_bin.translation() = Eigen::Vector3d(to.x, to.y, top + above);
      const Eigen::Isometry3d flange = world_to_base * cell.bin * tool_in_bin * tool_to_flange;
      std::optional<exec::Joints> q =
          exec::NearestSolution(cell.kinematics, cell.limits, flange, previous);
      if (!q) break;
      configurations.push_back(*q);
      previous = *q;  // the descent continues from the placement's configuration
    }
    if (configurations.size() != heights.size()) continue;
    configurations.resize(descent);  // the safe height is the transfer's, not the descent's
    if (descent_free(configurations)) return true;
  }
  return false;
}

PlacementPredicate ReachPredicate(exec::Cell cell, double metres_per_tick, const Dims& bin_size) {
  return [cell = std::move(cell), metres_per_tick, bin_size](int, const Box& placement,
                                                             std::span<const Box> placed) {
    return CellReaches(cell, metres_per_tick, bin_size, placement, placed);
  };
}

std::string OutOfReachReason(const std::string& cell_name) {
  return "out of reach of cell " + cell_name +
         ": no position in an empty bin the arm reaches within its joint limits (tool down at "
         "the top centre, at every step up to the approach height and at the safe height above "
         "it) and approaches from above without collision";
}

}  // namespace jp::api
