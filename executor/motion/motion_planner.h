// What the executor asks of motion planning: one box moved from where it is (the conveyor, or its
// sensed pose in the bin for an FRM retry) to a target pose, as time-parameterised segments that
// are collision-free against the bin, the boxes already placed and the carried box. The
// interface lets the FRM loop (execute.h) be tested with a fake; ArmMotionPlanner
// (arm_motion_planner.h) is the real one (analytic IK, FCL, OMPL RRT-Connect when the direct
// path collides).
#pragma once

#include <optional>
#include <vector>

#include "core/model/status.h"
#include "executor/cell/cell.h"
#include "executor/motion/trajectory.h"

namespace jp::exec {

// A box's pose in the bin frame: its base centre (x, y, z, metres) and yaw about z (radians).
struct BoxPose {
  double x = 0, y = 0, z = 0, yaw = 0;
};

struct SceneBox {
  std::array<double, 3> size{};  // metres, along the box's own axes
  BoxPose pose;
};

// Obstacles in the bin (the cell gives the bin's pose, walls and the conveyor).
struct Scene {
  std::array<double, 3> bin_size{};  // metres (inner size for a bin, deck for a pallet)
  std::vector<SceneBox> placed;      // as sensed, in placement order
};

struct MoveRequest {
  std::array<double, 3> box_size{};  // metres, as placed (the plan's orientation)
  std::optional<BoxPose> from;       // nullopt: the conveyor's pick pose (Cell::pick)
  BoxPose to;
  Joints start{};         // where the arm is now
  double start_time = 0;  // s since the execution began
  // The arm rests on the box it released last (the previous move had end_on_release): this
  // move first retreats from it, blended into its way to the grasp.
  bool retreat_first = false;
  // End after the release dwell, the cup still on the box; the next move (retreat_first) or
  // MotionPlanner::PlanRetreat retreats. false: end with the retreat, at rest above the stack.
  bool end_on_release = false;
};

struct MovePlan {
  std::vector<Segment> segments;  // pick/regrasp .. retreat, consecutive in time
  Joints end{};
  int rrt_calls = 0;  // segments that needed the sampling planner
  int unblended = 0;  // chains of stages kept rest to rest because their blend collided
};

class MotionPlanner {
 public:
  virtual ~MotionPlanner() = default;
  // kFailedPrecondition when the target cannot be reached (IK or collision), naming the stage.
  virtual Result<MovePlan> PlanMove(const Cell& cell, const Scene& scene,
                                    const MoveRequest& request) = 0;
  // Only the retreat from a released box (in `scene`) at `start`, after a move that ended on
  // its release. A planner without retreats (a test's fake) returns no segments.
  virtual Result<MovePlan> PlanRetreat(const Cell& cell, const Scene& scene, const Joints& start,
                                       double start_time) {
    (void)cell;
    (void)scene;
    (void)start_time;
    MovePlan plan;
    plan.end = start;
    return plan;
  }
};

}  // namespace jp::exec
