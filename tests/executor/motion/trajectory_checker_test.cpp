// The checker's own tests: it must be able to fail.
#include "tests/executor/motion/trajectory_checker.h"

#include <cmath>

#include <gtest/gtest.h>

#include "executor/cell/reference_cells.h"
#include "executor/kinematics/opw.h"
#include "executor/motion/arm_motion_planner.h"
#include "tests/executor/motion/test_cell.h"

// The checker is compiled here, once per test binary: the test glob (tests/CMakeLists.txt)
// takes *_test.cpp files only.
#include "tests/executor/motion/trajectory_checker.cpp"  // NOLINT(bugprone-suspicious-include)

namespace jp::exec::testing {
namespace {

TEST(TrajectoryChecker, PassesATimedSegmentAndFlagsOneTooFast) {
  const Cell cell = MotionTestCell();
  Joints b = cell.home;
  b[0] += 1.0;
  b[4] -= 0.3;
  Segment s = TimeParameterise(Stage::kTransfer, cell.limits, {cell.home, b}, 0, false);
  EXPECT_TRUE(CheckLimits(cell.limits, SampleAll({s}, cell.rate_hz)).empty());
  Segment fast = s;
  fast.durations[0] *= 0.9;  // 10 % quicker: over the speed limit (it cruises at it)
  const auto problems = CheckLimits(cell.limits, SampleAll({fast}, cell.rate_hz));
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].find("over the limit"), std::string::npos) << problems[0];
  Segment jerky = s;
  jerky.accel_times[0] *= 0.8;  // same duration, harder acceleration
  EXPECT_FALSE(CheckLimits(cell.limits, SampleAll({jerky}, cell.rate_hz)).empty());
  Joints out = cell.home;
  out[1] = cell.limits.upper[1] + 0.01;
  EXPECT_FALSE(CheckLimits(cell.limits, {{0, out}}).empty());
}

TEST(TrajectoryChecker, FlagsAGapBetweenSegments) {
  const Cell cell = MotionTestCell();
  Joints b = cell.home;
  b[0] += 0.5;
  const Segment s1 = TimeParameterise(Stage::kLift, cell.limits, {cell.home, b}, 0, true);
  Segment s2 = Dwell(Stage::kRelease, b, 0.2, s1.Duration(), false);
  EXPECT_TRUE(CheckContinuity({s1, s2}).empty());
  s2.start_time += 0.01;
  EXPECT_FALSE(CheckContinuity({s1, s2}).empty());
  Segment s3 = Dwell(Stage::kRelease, cell.home, 0.2, s1.Duration(), false);
  EXPECT_FALSE(CheckContinuity({s1, s3}).empty());
}

// Blended pieces: two cut halves of one path pass; a velocity jump between them, a point off
// its piece and a piece too quick are each flagged.
TEST(TrajectoryChecker, ChecksBlendedPointsAndVelocityContinuity) {
  const Cell cell = MotionTestCell();
  Joints b = cell.home, c = cell.home;
  b[0] += 0.8;
  c[0] += 0.8;
  c[1] += 0.4;
  const auto path = Blend(cell.limits, {cell.home, b, c});
  ASSERT_TRUE(path);
  const double cut = std::round(path->knot_times[1] * cell.rate_hz) / cell.rate_hz;
  const Segment s1 = Cut(*path, 0, cut, Stage::kLift, 0, true, {});
  const Segment s2 = Cut(*path, cut, path->Duration(), Stage::kTransfer, cut, true, {});
  const std::vector<Segment> both = {s1, s2};
  EXPECT_TRUE(CheckContinuity(both).empty());
  EXPECT_TRUE(CheckPoints(cell.limits, both).empty());
  EXPECT_TRUE(CheckLimits(cell.limits, SampleAll(both, cell.rate_hz)).empty());

  Segment jump = s2;  // the same position, another velocity
  jump.points.front().velocity[0] *= 0.5;
  const auto problems = CheckContinuity({s1, jump});
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].find("rad/s"), std::string::npos) << problems[0];

  Segment off = s1;  // a point moved 1 mrad from where its piece puts it
  off.points[1].q[0] += 1e-3;
  EXPECT_FALSE(CheckPoints(cell.limits, {off}).empty());

  Segment quick = s1;  // the same path in 80 % of the time: speeds and accelerations over
  for (MotionPoint& p : quick.points) {
    p.time *= 0.8;
    for (double& v : p.velocity) v /= 0.8;
  }
  const auto fast = CheckPoints(cell.limits, {quick});
  ASSERT_FALSE(fast.empty());
  EXPECT_NE(fast[0].find("over the limit"), std::string::npos) << fast[0];
}

TEST(TrajectoryChecker, FlagsTheArmInAPlacedBox) {
  const Cell cell = MotionTestCell();
  Scene scene;
  scene.bin_size = {1.2, 0.8, 1.5};
  MoveRequest request;
  request.box_size = {0.3, 0.3, 0.2};
  request.start = cell.home;
  const std::vector<Segment> dwell = {Dwell(Stage::kPick, cell.home, 0.1, 0, false)};
  EXPECT_TRUE(CheckCollisions(cell, scene, request, dwell).empty());
  const Eigen::Vector3d face =
      cell.bin.inverse() *
      (cell.base * ForwardKinematics(cell.kinematics, cell.home) * cell.tool).translation();
  scene.placed.push_back({{0.3, 0.3, 0.3}, {face.x(), face.y(), face.z() - 0.15, 0}});
  const auto problems = CheckCollisions(cell, scene, request, dwell);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("placed box 0"), std::string::npos) << problems[0];
}

// A move planned on an empty pallet, checked against neighbours: one touching the target
// passes (exact contact), one 5 mm into it is a collision of the carried box.
TEST(TrajectoryChecker, TouchingNeighboursPassAndOverlappingOnesDoNot) {
  const Cell cell = KukaKr120R2500Pro();
  Scene empty;
  empty.bin_size = {1.2, 0.8, 1.5};
  MoveRequest request;
  request.box_size = {0.4, 0.4, 0.25};
  request.to = {0.6, 0.2, 0, 0};
  request.start = cell.home;
  // Rest to rest: straight down onto the target, as a plan among such neighbours would be (a
  // blended plan is only valid in the scene it was checked in: it may cut the corner there).
  ArmMotionParams params;
  params.blend = false;
  auto plan = MakeArmMotionPlanner(params)->PlanMove(cell, empty, request);
  ASSERT_TRUE(plan.ok()) << plan.status().message();
  Scene touching = empty;
  touching.placed.push_back({{0.4, 0.4, 0.25}, {0.2, 0.2, 0, 0}});
  touching.placed.push_back({{0.4, 0.4, 0.25}, {0.6, 0.6, 0, 0}});
  EXPECT_TRUE(CheckCollisions(cell, touching, request, plan->segments).empty());
  Scene overlapping = empty;
  overlapping.placed.push_back({{0.4, 0.4, 0.25}, {0.205, 0.2, 0, 0}});
  const auto problems = CheckCollisions(cell, overlapping, request, plan->segments);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].find("carried box vs placed box 0"), std::string::npos) << problems[0];
}

}  // namespace
}  // namespace jp::exec::testing
