#include "executor/motion/arm_motion_planner.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "bench/cycle_order.h"
#include "executor/cell/reference_cells.h"
#include "executor/kinematics/opw.h"
#include "tests/executor/motion/trajectory_checker.h"

namespace jp::exec {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 20 cartons on the EUR pallet (plan frame: x along the 1.2 m side), touching their neighbours
// and the boxes below: 6 of 0.4 x 0.4 x 0.25, then 8 of 0.3 x 0.4 x 0.2, 4 of them turned by
// a quarter (0.4 x 0.3 boxes with yaw 90 deg), then 6 of 0.4 x 0.4 x 0.25 again. Built from
// the plan's origin (the far edge) towards the robot, layer by layer.
std::vector<SceneBox> TwentyBoxes() {
  std::vector<SceneBox> boxes;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 3; ++i)
      boxes.push_back({{0.4, 0.4, 0.25}, {0.2 + 0.4 * i, 0.2 + 0.4 * j, 0, 0}});
  }
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 4; ++i) {
      if (j == 1) {
        boxes.push_back({{0.4, 0.3, 0.2}, {0.15 + 0.3 * i, 0.6, 0.25, kPi / 2}});
      } else {
        boxes.push_back({{0.3, 0.4, 0.2}, {0.15 + 0.3 * i, 0.2, 0.25, 0}});
      }
    }
  }
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 3; ++i) {
      boxes.push_back({{0.4, 0.4, 0.25}, {0.2 + 0.4 * i, 0.2 + 0.4 * j, 0.45, 0}});
    }
  }
  return boxes;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// The 20 boxes moved one by one, the scene growing; every move passes the checker. With
// `retreat_with_next` each move ends on its release and the next one retreats first (as
// Execute plans in simulate mode), the last box's retreat planned by PlanRetreat. Returns the
// planned seconds and counts the blended segments.
double PlanBoxes(const Cell& cell, const ArmMotionParams& params,
                 const std::vector<SceneBox>& boxes, bool retreat_with_next = false,
                 int* blended = nullptr) {
  auto planner = MakeArmMotionPlanner(params);
  Scene scene;
  scene.bin_size = {kEurPalletLength, kEurPalletWidth, 1.5};
  Joints q = cell.home;
  double t = 0;
  for (const SceneBox& box : boxes) {
    MoveRequest request;
    request.box_size = box.size;
    request.to = box.pose;
    request.start = q;
    request.start_time = t;
    request.retreat_first = retreat_with_next && !scene.placed.empty();
    request.end_on_release = retreat_with_next;
    auto plan = planner->PlanMove(cell, scene, request);
    EXPECT_TRUE(plan.ok()) << "box " << scene.placed.size() << ": " << plan.status().message();
    if (!plan.ok()) return t;
    const auto problems = testing::CheckMove(cell, scene, request, plan->segments);
    EXPECT_TRUE(problems.empty()) << "box " << scene.placed.size() << ":\n" << Join(problems);
    // The stages in MoveIt Task Constructor's order.
    std::vector<Stage> stages;
    for (const Segment& s : plan->segments) {
      if (stages.empty() || stages.back() != s.stage) stages.push_back(s.stage);
      if (blended && s.Blended()) ++*blended;
    }
    std::vector<Stage> expected = {Stage::kPick,     Stage::kLift,  Stage::kTransfer,
                                   Stage::kApproach, Stage::kPlace, Stage::kRelease};
    if (request.retreat_first) expected.insert(expected.begin(), Stage::kRetreat);
    if (!request.end_on_release) expected.push_back(Stage::kRetreat);
    // A transfer that arrives at the pre-place height (lower_transfers) leaves no approach.
    if (params.lower_transfers &&
        std::find(stages.begin(), stages.end(), Stage::kApproach) == stages.end()) {
      expected.erase(std::find(expected.begin(), expected.end(), Stage::kApproach));
    }
    EXPECT_EQ(stages, expected);
    // The box ends where the plan puts it: the cup face on its top-face centre.
    const auto place = std::find_if(plan->segments.begin(), plan->segments.end(),
                                    [](const Segment& s) { return s.stage == Stage::kPlace; });
    EXPECT_NE(place, plan->segments.end());
    if (place == plan->segments.end()) return t;
    const Joints placed = Evaluate(*place, place->Duration());  // where the place ends
    const Eigen::Vector3d face =
        (cell.base * ForwardKinematics(cell.kinematics, placed) * cell.tool).translation();
    const Eigen::Vector3d top =
        cell.bin * Eigen::Vector3d(box.pose.x, box.pose.y, box.pose.z + box.size[2]);
    EXPECT_LT((face - top).norm(), 1e-6);
    q = plan->end;
    t = plan->segments.back().start_time + plan->segments.back().Duration();
    scene.placed.push_back(box);
  }
  if (retreat_with_next) {
    auto retreat = planner->PlanRetreat(cell, scene, q, t);
    EXPECT_TRUE(retreat.ok()) << retreat.status().message();
    if (!retreat.ok()) return t;
    EXPECT_FALSE(retreat->segments.empty());
    MoveRequest after;
    after.box_size = {0.01, 0.01, 0.01};
    after.start = q;
    after.start_time = t;
    after.to = scene.placed.back().pose;
    const auto problems = testing::CheckMove(cell, scene, after, retreat->segments);
    EXPECT_TRUE(problems.empty()) << "final retreat:\n" << Join(problems);
    t = retreat->segments.back().start_time + retreat->segments.back().Duration();
  }
  return t;
}

double PlanTwentyBoxes(const Cell& cell, const ArmMotionParams& params,
                       bool retreat_with_next = false, int* blended = nullptr) {
  return PlanBoxes(cell, params, TwentyBoxes(), retreat_with_next, blended);
}

TEST(ArmMotionPlanner, TwentyBoxesOnTheKr120PalletPassTheChecker) {
  PlanTwentyBoxes(KukaKr120R2500Pro(), {});
}

TEST(ArmMotionPlanner, TwentyBoxesOnTheKr150PalletPassTheChecker) {
  PlanTwentyBoxes(KukaKr150R3100_2(), {});
}

// Blended and retreating with the next move (Execute's simulate mode): every move passes the
// checker (limits, velocity continuity between the stages, collisions), and the 20 boxes take
// less time than rest to rest.
TEST(ArmMotionPlanner, TwentyBlendedBoxesPassTheCheckerAndAreQuicker) {
  for (const Cell& cell : {KukaKr120R2500Pro(), KukaKr150R3100_2()}) {
    SCOPED_TRACE(cell.name);
    int blended = 0;
    const double quick = PlanTwentyBoxes(cell, {}, true, &blended);
    EXPECT_GE(blended, 20 * 4);  // at least pick, lift, transfer and the approach of each box
    ArmMotionParams stops;
    stops.blend = false;
    int none = 0;
    const double slow = PlanTwentyBoxes(cell, stops, false, &none);
    EXPECT_EQ(none, 0);
    EXPECT_LT(quick, 0.85 * slow) << quick << " s blended vs " << slow << " s rest to rest";
  }
}

TEST(ArmMotionPlanner, TwentyBoxesWithLoweredTransfersPassTheChecker) {
  ArmMotionParams params;
  params.lower_transfers = true;
  PlanTwentyBoxes(KukaKr120R2500Pro(), params);
}

// The cycle benchmark's 50-carton plan (bench/cycle_order.h, stack 1.09 m) as cycle_bench
// plans it at the defaults: every move passes the independent checker on both cells, so the
// figures in docs/benchmarks.md ("Cycle") are of checked trajectories.
TEST(ArmMotionPlanner, TheCycleBenchmarksFiftyBoxesPassTheChecker) {
  auto plan = PlanCyclePallet(1200);
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  const std::vector<SceneBox> boxes = CycleBoxes(plan->bins.at(0).placements);
  ASSERT_EQ(boxes.size(), 50u);
  for (const Cell& cell : {KukaKr120R2500Pro(), KukaKr150R3100_2()}) {
    SCOPED_TRACE(cell.name);
    int blended = 0;
    const double seconds = PlanBoxes(cell, {}, boxes, true, &blended);
    EXPECT_GT(blended, 50 * 5);
    EXPECT_GT(seconds, 0);
  }
}

Scene EmptyPallet() {
  Scene scene;
  scene.bin_size = {kEurPalletLength, kEurPalletWidth, 1.5};
  return scene;
}

// A box (bin frame) standing on the floor at a world point beside the pallet.
SceneBox PillarAt(const Cell& cell, double world_x, double world_y, double height_world) {
  const Eigen::Vector3d at = cell.bin.inverse() * Eigen::Vector3d(world_x, world_y, 0);
  return {{0.3, 0.3, height_world}, {at.x(), at.y(), at.z(), 0}};
}

// A pillar between the conveyor and the pallet blocks the direct transfer: RRT-Connect goes
// round it, and its shortcut path passes the independent checker.
TEST(ArmMotionPlanner, APillarInTheWayForcesTheSamplingPlanner) {
  const Cell cell = KukaKr120R2500Pro();
  MoveRequest request;
  request.box_size = {0.4, 0.3, 0.25};
  request.to = {0.2, 0.15, 0, 0};
  request.start = cell.home;
  auto planner = MakeArmMotionPlanner();
  auto free_plan = planner->PlanMove(cell, EmptyPallet(), request);
  ASSERT_TRUE(free_plan.ok()) << free_plan.status().message();
  EXPECT_EQ(free_plan->rrt_calls, 0);

  Scene scene = EmptyPallet();
  scene.placed.push_back(PillarAt(cell, 1.25, -1.25, 1.6));
  auto plan = planner->PlanMove(cell, scene, request);
  ASSERT_TRUE(plan.ok()) << plan.status().message();
  EXPECT_GE(plan->rrt_calls, 1);
  const auto problems = testing::CheckMove(cell, scene, request, plan->segments);
  EXPECT_TRUE(problems.empty()) << Join(problems);
  // The way round is longer than the direct transfer.
  auto transfer_time = [](const MovePlan& p) {
    double t = 0;
    for (const Segment& s : p.segments) {
      if (s.stage == Stage::kTransfer) t += s.Duration();
    }
    return t;
  };
  EXPECT_GT(transfer_time(*plan), transfer_time(*free_plan));
}

TEST(ArmMotionPlanner, AnUnreachableTargetFailsNamingTheStage) {
  const Cell cell = KukaKr120R2500Pro();
  MoveRequest request;
  request.box_size = {0.4, 0.3, 0.25};
  request.to = {6.0, 0.4, 0, 0};  // 5.6 m from the base
  request.start = cell.home;
  auto plan = MakeArmMotionPlanner()->PlanMove(cell, EmptyPallet(), request);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(plan.status().message().find("transfer: unreachable"), std::string::npos)
      << plan.status().message();
}

TEST(ArmMotionPlanner, ATargetInsideAPlacedBoxFailsWithTheCollision) {
  const Cell cell = KukaKr120R2500Pro();
  Scene scene = EmptyPallet();
  scene.placed.push_back({{0.4, 0.4, 0.25}, {0.2, 0.2, 0, 0}});
  MoveRequest request;
  request.box_size = {0.4, 0.4, 0.25};
  request.to = {0.3, 0.2, 0, 0};  // overlaps the placed box by 0.3 m
  request.start = cell.home;
  auto plan = MakeArmMotionPlanner()->PlanMove(cell, scene, request);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(plan.status().message().find("collision: carried box vs placed box 0"),
            std::string::npos)
      << plan.status().message();
}

// The FRM's retry: a placed box (in the scene as sensed) picked up where it lies and put down
// again 5 mm over; its neighbours touch it, so the lift and the place are strict.
TEST(ArmMotionPlanner, ARegraspMovesAPlacedBoxAmongItsNeighbours) {
  for (const Cell& cell : {KukaKr120R2500Pro(), KukaKr150R3100_2()}) {
    SCOPED_TRACE(cell.name);
    Scene scene = EmptyPallet();
    for (int i = 0; i < 3; ++i)
      scene.placed.push_back({{0.4, 0.4, 0.25}, {0.2 + 0.4 * i, 0.2, 0, 0}});
    scene.placed.push_back({{0.4, 0.4, 0.25}, {0.2, 0.6, 0, 0}});
    MoveRequest request;
    request.box_size = {0.4, 0.4, 0.25};
    request.from = scene.placed[1].pose;  // the middle of the first row
    request.to = {0.6, 0.205, 0, 0};      // 5 mm towards the robot's side, still clear
    request.start = cell.home;
    request.start_time = 12.5;
    auto plan = MakeArmMotionPlanner()->PlanMove(cell, scene, request);
    ASSERT_TRUE(plan.ok()) << plan.status().message();
    ASSERT_FALSE(plan->segments.empty());
    EXPECT_EQ(plan->segments.front().stage, Stage::kRegrasp);
    EXPECT_EQ(plan->segments.front().start_time, 12.5);
    const auto problems = testing::CheckMove(cell, scene, request, plan->segments);
    EXPECT_TRUE(problems.empty()) << Join(problems);
  }
}

// The FRM's retry as Execute plans it in simulate mode: the move ends on the release, the box
// is sensed 4 mm off, and the regrasp starts by retreating from it (blended into the way back
// down onto its sensed pose); both moves pass the checker, the second from rest on the box.
TEST(ArmMotionPlanner, ARegraspAfterTheReleaseRetreatsFirst) {
  for (const Cell& cell : {KukaKr120R2500Pro(), KukaKr150R3100_2()}) {
    SCOPED_TRACE(cell.name);
    Scene scene = EmptyPallet();
    scene.placed.push_back({{0.4, 0.4, 0.25}, {0.2, 0.2, 0, 0}});
    auto planner = MakeArmMotionPlanner();
    MoveRequest place;
    place.box_size = {0.4, 0.4, 0.25};
    place.to = {0.6, 0.6, 0, 0};  // beside the placed box's corner
    place.start = cell.home;
    place.end_on_release = true;
    auto first = planner->PlanMove(cell, scene, place);
    ASSERT_TRUE(first.ok()) << first.status().message();
    EXPECT_EQ(first->segments.back().stage, Stage::kRelease);
    EXPECT_TRUE(testing::CheckMove(cell, scene, place, first->segments).empty());
    MoveRequest retry;
    retry.box_size = place.box_size;
    retry.from = BoxPose{0.6, 0.604, 0, 0};  // where it was sensed
    retry.to = {0.6, 0.596, 0, 0};           // the negated error
    retry.start = first->end;
    retry.start_time = first->segments.back().start_time + first->segments.back().Duration();
    retry.retreat_first = true;
    retry.end_on_release = true;
    auto second = planner->PlanMove(cell, scene, retry);
    ASSERT_TRUE(second.ok()) << second.status().message();
    EXPECT_EQ(second->segments.front().stage, Stage::kRetreat);
    const auto problems = testing::CheckMove(cell, scene, retry, second->segments);
    EXPECT_TRUE(problems.empty()) << Join(problems);
  }
}

// A tote with 0.4 m walls on the deck: boxes put into its corners touch two walls each.
TEST(ArmMotionPlanner, BoxesGoIntoTheCornersOfATote) {
  Cell cell = KukaKr120R2500Pro();
  cell.bin_walls = true;
  cell.wall_height = 0.4;
  auto planner = MakeArmMotionPlanner();
  Scene scene = EmptyPallet();
  Joints q = cell.home;
  const std::vector<SceneBox> boxes = {{{0.4, 0.3, 0.3}, {0.2, 0.15, 0, 0}},
                                       {{0.4, 0.3, 0.3}, {1.0, 0.65, 0, 0}},
                                       {{0.3, 0.4, 0.2}, {1.05, 0.2, 0, 0}}};
  for (const SceneBox& box : boxes) {
    MoveRequest request;
    request.box_size = box.size;
    request.to = box.pose;
    request.start = q;
    auto plan = planner->PlanMove(cell, scene, request);
    ASSERT_TRUE(plan.ok()) << plan.status().message();
    const auto problems = testing::CheckMove(cell, scene, request, plan->segments);
    EXPECT_TRUE(problems.empty()) << Join(problems);
    q = plan->end;
    scene.placed.push_back(box);
  }
}

TEST(ArmMotionPlanner, AStartOutsideTheLimitsIsRefused) {
  const Cell cell = KukaKr120R2500Pro();
  MoveRequest request;
  request.box_size = {0.4, 0.3, 0.25};
  request.start = cell.home;
  request.start[1] = cell.limits.upper[1] + 0.1;
  auto plan = MakeArmMotionPlanner()->PlanMove(cell, EmptyPallet(), request);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace jp::exec
