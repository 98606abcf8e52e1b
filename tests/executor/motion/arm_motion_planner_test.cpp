#include "executor/motion/arm_motion_planner.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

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

TEST(ArmMotionPlanner, TwentyBoxesOnTheReferencePalletPassTheChecker) {
  for (const Cell& cell : {KukaKr120R2500Pro(), KukaKr150R3100_2()}) {
    SCOPED_TRACE(cell.name);
    auto planner = MakeArmMotionPlanner();
    Scene scene;
    scene.bin_size = {kEurPalletLength, kEurPalletWidth, 1.5};
    Joints q = cell.home;
    double t = 0;
    for (const SceneBox& box : TwentyBoxes()) {
      MoveRequest request;
      request.box_size = box.size;
      request.to = box.pose;
      request.start = q;
      request.start_time = t;
      auto plan = planner->PlanMove(cell, scene, request);
      ASSERT_TRUE(plan.ok()) << "box " << scene.placed.size() << ": " << plan.status().message();
      const auto problems = testing::CheckMove(cell, scene, request, plan->segments);
      EXPECT_TRUE(problems.empty()) << "box " << scene.placed.size() << ":\n" << Join(problems);
      // The stages in MoveIt Task Constructor's order.
      std::vector<Stage> stages;
      for (const Segment& s : plan->segments) {
        if (stages.empty() || stages.back() != s.stage) stages.push_back(s.stage);
      }
      EXPECT_EQ(stages,
                (std::vector<Stage>{Stage::kPick, Stage::kLift, Stage::kTransfer, Stage::kApproach,
                                    Stage::kPlace, Stage::kRelease, Stage::kRetreat}));
      // The box ends where the plan puts it: the cup face on its top-face centre.
      const auto place_it = std::find_if(plan->segments.begin(), plan->segments.end(),
                                         [](const Segment& s) { return s.stage == Stage::kPlace; });
      ASSERT_NE(place_it, plan->segments.end());
      const Segment& place = *place_it;
      const Eigen::Vector3d face =
          (cell.base * ForwardKinematics(cell.kinematics, place.knots.back()) * cell.tool)
              .translation();
      const Eigen::Vector3d top =
          cell.bin * Eigen::Vector3d(box.pose.x, box.pose.y, box.pose.z + box.size[2]);
      EXPECT_LT((face - top).norm(), 1e-6);
      q = plan->end;
      t = plan->segments.back().start_time + plan->segments.back().Duration();
      scene.placed.push_back(box);
    }
  }
}

}  // namespace
}  // namespace jp::exec
