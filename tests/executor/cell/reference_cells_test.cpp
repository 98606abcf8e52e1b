#include "executor/cell/reference_cells.h"

#include <cmath>

#include <gtest/gtest.h>

#include "executor/kinematics/opw.h"

namespace jp::exec {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

TEST(ReferenceCells, NamesLookUpTheirCells) {
  const std::vector<std::string> names = ReferenceCellNames();
  ASSERT_EQ(names, (std::vector<std::string>{"kr120r2500pro", "kr150r3100-2"}));
  for (const std::string& name : names) {
    const std::optional<Cell> cell = ReferenceCell(name);
    ASSERT_TRUE(cell.has_value()) << name;
    EXPECT_EQ(cell->name, name);
    EXPECT_EQ(cell->version, Cell::kVersion);
  }
  EXPECT_FALSE(ReferenceCell("kr120").has_value());
  EXPECT_FALSE(ReferenceCell("").has_value());
}

// The issue's parameters, verbatim.
TEST(ReferenceCells, Kr120R2500ProHasTheIssuesKinematicsAndLimits) {
  const Cell cell = KukaKr120R2500Pro();
  const OpwParams& p = cell.kinematics;
  EXPECT_EQ(p.a1, 0.35);
  EXPECT_EQ(p.a2, 0.041);
  EXPECT_EQ(p.b, 0);
  EXPECT_EQ(p.c1, 0.675);
  EXPECT_EQ(p.c2, 1.15);
  EXPECT_EQ(p.c3, 1.0);
  EXPECT_EQ(p.c4, 0.215);
  EXPECT_EQ(p.signs, (std::array<int, 6>{-1, 1, 1, -1, 1, -1}));
  const Joints offsets{0, -90 * kDeg, 0, 0, 0, 0};
  const Joints lower{-185, -155, -130, -350, -130, -350}, upper{185, 35, 154, 350, 130, 350};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(p.offsets[i], offsets[i], 1e-15) << i;
    EXPECT_NEAR(cell.limits.lower[i], lower[i] * kDeg, 1e-12) << i;
    EXPECT_NEAR(cell.limits.upper[i], upper[i] * kDeg, 1e-12) << i;
  }
}

TEST(ReferenceCells, Kr150R3100_2HasTheIssuesKinematicsAndKukasConvention) {
  const Cell cell = KukaKr150R3100_2();
  const OpwParams& p = cell.kinematics;
  EXPECT_EQ(p.a1, 0.33);
  EXPECT_EQ(p.a2, -0.115);
  EXPECT_EQ(p.b, 0);
  EXPECT_EQ(p.c1, 0.645);
  EXPECT_EQ(p.c2, 1.35);
  EXPECT_EQ(p.c3, 1.42);
  EXPECT_EQ(p.c4, 0.215);
  EXPECT_EQ(p.signs, KukaKr120R2500Pro().kinematics.signs);
  EXPECT_EQ(p.offsets, KukaKr120R2500Pro().kinematics.offsets);
}

TEST(ReferenceCells, LimitsAreUsableAndHomeIsWithinThem) {
  for (const std::string& name : ReferenceCellNames()) {
    const Cell cell = *ReferenceCell(name);
    for (int i = 0; i < 6; ++i) {
      EXPECT_LT(cell.limits.lower[i], cell.limits.upper[i]) << name << " " << i;
      EXPECT_GT(cell.limits.max_speed[i], 0) << name << " " << i;
      EXPECT_GT(cell.limits.max_accel[i], 0) << name << " " << i;
    }
    EXPECT_TRUE(WithinLimits(cell.limits, cell.home)) << name;
    EXPECT_GT(cell.approach_height, 0);
    EXPECT_GT(cell.safe_height, 0);
    EXPECT_EQ(cell.rate_hz, 250);
  }
}

// The issue's fixed layout.
TEST(ReferenceCells, LayoutIsTheIssues) {
  for (const std::string& name : ReferenceCellNames()) {
    const Cell cell = *ReferenceCell(name);
    EXPECT_TRUE(cell.base.isApprox(Eigen::Isometry3d::Identity()));
    EXPECT_TRUE(cell.pick.translation().isApprox(Eigen::Vector3d(0, -1.6, 0.9)));
    EXPECT_TRUE(cell.pick.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ()));
    // The pallet deck's centre, in the bin frame, is at (1.5, 0, 0.15) in the world.
    const Eigen::Vector3d centre =
        cell.bin * Eigen::Vector3d(kEurPalletLength / 2, kEurPalletWidth / 2, 0);
    EXPECT_TRUE(centre.isApprox(Eigen::Vector3d(1.5, 0, 0.15))) << centre.transpose();
    EXPECT_TRUE(cell.bin.linear().col(2).isApprox(Eigen::Vector3d::UnitZ()));
    EXPECT_GT(cell.tool.translation().z(), 0.2);
    EXPECT_LT(cell.tool.translation().z(), 0.3);
  }
}

// The tool pointing down (z = world -z) at `at` (world), turned by `yaw` about the vertical.
Eigen::Isometry3d ToolDownAt(const Eigen::Vector3d& at, double yaw) {
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  tool.translation() = at;
  tool.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))
                      .matrix();
  return tool;
}

// What the motion planner relies on: from home, a configuration within limits reaches the
// pick pose and every corner of the pallet at several stack heights with the tool pointing
// down, at the approach and safe heights above them too, for box yaws 0 and 90 degrees. (Stacks
// up to 0.8 m: at 1.2 m plus 0.45 m above it the KR 120's far corners are out of its reach.)
TEST(ReferenceCells, ArmReachesThePickAndEveryPalletCornerWithTheToolDown) {
  for (const std::string& name : ReferenceCellNames()) {
    const Cell cell = *ReferenceCell(name);
    std::vector<Eigen::Vector3d> points;
    for (double above : {0.0, cell.approach_height, cell.approach_height + cell.safe_height}) {
      points.push_back(cell.pick.translation() + Eigen::Vector3d(0, 0, above));
      for (double stack : {0.0, 0.4, 0.8}) {
        for (double x : {0.0, kEurPalletLength}) {
          for (double y : {0.0, kEurPalletWidth}) {
            points.push_back(cell.bin * Eigen::Vector3d(x, y, stack + above));
          }
        }
      }
    }
    for (const Eigen::Vector3d& point : points) {
      for (double yaw : {0.0, kPi / 2}) {
        const Eigen::Isometry3d tool = ToolDownAt(point, yaw);
        const Eigen::Isometry3d flange = cell.base.inverse() * tool * cell.tool.inverse();
        const std::optional<Joints> q =
            NearestSolution(cell.kinematics, cell.limits, flange, cell.home);
        ASSERT_TRUE(q.has_value()) << name << " at " << point.transpose() << " yaw " << yaw;
        EXPECT_TRUE(WithinLimits(cell.limits, *q));
        const Eigen::Isometry3d reached =
            cell.base * ForwardKinematics(cell.kinematics, *q) * cell.tool;
        EXPECT_LT((reached.translation() - point).norm(), 1e-6);
        EXPECT_TRUE(reached.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-9));
      }
    }
  }
}

}  // namespace
}  // namespace jp::exec
