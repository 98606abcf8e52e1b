#include "core/shape/voxelize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace jp {
namespace {

constexpr double kPi = std::numbers::pi;

// Voxel count of a pose against the solid's analytic volume over the voxel's.
double CountOverAnalytic(const ShapePose& pose, double volume, double voxel) {
  return static_cast<double>(pose.voxels) / (volume / (voxel * voxel * voxel));
}

TEST(VoxelizePose, CylinderSphereTorusMatchTheirVolumes) {
  const double e = 2;
  const Eigen::Matrix3d id = Eigen::Matrix3d::Identity();
  Result<ShapePose> cyl = VoxelizePose(PrimitiveSource({PrimitiveKind::kCylinder, 40, 80}), id, e);
  ASSERT_TRUE(cyl.ok()) << cyl.status().message();
  EXPECT_NEAR(CountOverAnalytic(*cyl, kPi * 40 * 40 * 80, e), 1.0, 0.02);
  EXPECT_EQ(cyl->cells[2], 40);  // 80 / 2, the axis stays z
  Result<ShapePose> ball = VoxelizePose(PrimitiveSource({PrimitiveKind::kSphere, 30}), id, e);
  ASSERT_TRUE(ball.ok());
  EXPECT_NEAR(CountOverAnalytic(*ball, 4.0 / 3 * kPi * 30 * 30 * 30, e), 1.0, 0.02);
  Primitive torus{PrimitiveKind::kTorus, 30};
  torus.tube = 10;
  Result<ShapePose> ring = VoxelizePose(PrimitiveSource(torus), id, e);
  ASSERT_TRUE(ring.ok());
  EXPECT_NEAR(CountOverAnalytic(*ring, 2 * kPi * kPi * 30 * 10 * 10, e), 1.0, 0.03);
  // A torus has a hole: the centre column is empty, its profiles say so.
  const int mid = ring->Column(ring->cells[0] / 2, ring->cells[1] / 2);
  EXPECT_EQ(ring->bottom[mid], -1);
  EXPECT_EQ(ring->top[mid], -1);
}

TEST(VoxelizePose, LBlockOnTheGridIsExactAndItsProfilesStep) {
  Primitive l{PrimitiveKind::kLBlock};
  l.size = {40, 20, 40};
  l.thickness = 10;
  Result<ShapePose> pose = VoxelizePose(PrimitiveSource(l), Eigen::Matrix3d::Identity(), 2);
  ASSERT_TRUE(pose.ok());
  EXPECT_EQ(pose->voxels, (40 * 20 * 10 + 10 * 20 * 30) / 8);
  EXPECT_EQ(pose->cells, (std::array<int, 3>{20, 10, 20}));
  // Under the upright leg (x < 10) the top is the full height; beyond it the foot's top.
  EXPECT_EQ(pose->top[pose->Column(0, 0)], 19);
  EXPECT_EQ(pose->top[pose->Column(10, 0)], 4);
  EXPECT_EQ(pose->bottom[pose->Column(10, 0)], 0);
}

TEST(VoxelizePose, RefusesGridsPastTheBound) {
  Result<ShapePose> pose =
      VoxelizePose(PrimitiveSource({PrimitiveKind::kSphere, 1000}), Eigen::Matrix3d::Identity(), 1);
  EXPECT_FALSE(pose.ok());
}

TEST(PrincipalAxes, RecoversTheAxesOfARotatedBox) {
  const Eigen::Matrix3d turn =
      (Eigen::AngleAxisd(0.4, Vec3::UnitZ()) * Eigen::AngleAxisd(0.3, Vec3::UnitX())).matrix();
  std::vector<Vec3> points;
  for (int x = 0; x < 30; ++x) {
    for (int y = 0; y < 15; ++y) {
      for (int z = 0; z < 5; ++z)
        points.push_back(turn * Vec3(2 * x, 2 * y, 2 * z) + Vec3(7, 8, 9));
    }
  }
  const PrincipalFrame f = PrincipalAxes(points);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(std::abs(f.axes.row(k).dot(turn.col(k))), 1.0, 1e-9) << "axis " << k;
  }
  EXPECT_NEAR(f.axes.determinant(), 1.0, 1e-9);
  EXPECT_TRUE(f.mean.isApprox(turn * Vec3(29, 14, 4) + Vec3(7, 8, 9), 1e-9));
}

TEST(BuildShape, ABoxRestsFlatFirstAndEveryPoseKeepsItsVolume) {
  Primitive l{PrimitiveKind::kLBlock};
  l.size = {60, 30, 10};
  l.thickness = 10;  // the L's two legs coincide: a 60 x 30 x 10 box
  Result<Shape> shape = BuildShape(PrimitiveSource(l), 2);
  ASSERT_TRUE(shape.ok()) << shape.status().message();
  ASSERT_GE(shape->poses.size(), 4u);
  // The most probable faces are the two big ones: the box lies flat, 5 voxels high.
  EXPECT_EQ(shape->poses[0].cells[2], 5);
  EXPECT_EQ(shape->poses[0].voxels, 30 * 15 * 5);
  EXPECT_GT(shape->poses[0].probability, 0.3);
  for (const ShapePose& p : shape->poses) {
    EXPECT_NEAR(p.voxels / 2250.0, 1.0, 0.1);
    Eigen::Matrix3d r;
    for (int k = 0; k < 9; ++k) r(k / 3, k % 3) = p.rotation[k];
    EXPECT_NEAR(r.determinant(), 1.0, 1e-9);
  }
}

TEST(BuildShape, CylinderStandsOnACapOrLiesOnItsSide) {
  Result<Shape> shape = BuildShape(PrimitiveSource({PrimitiveKind::kCylinder, 20, 40}), 2);
  ASSERT_TRUE(shape.ok());
  int standing = 0, lying = 0;
  for (const ShapePose& p : shape->poses) {
    if (p.cells[2] == 20) ++standing;  // 40 high, the axis up
    if (p.cells[2] == 20 && p.cells[0] == 20 && p.cells[1] == 20) continue;
    if (p.cells[2] == 20 && (p.cells[0] > 20 || p.cells[1] > 20)) ++lying;
  }
  EXPECT_GE(standing, 1);
  EXPECT_GE(lying, 1);
}

TEST(BoxShape, OnePosePerOrientationRoundedUpToVoxels) {
  const Shape box = BoxShape({5, 4, 3}, Rotation::kUpright, 2, kAnyAxisVertical);
  ASSERT_EQ(box.poses.size(), 2u);
  EXPECT_EQ(box.poses[0].cells, (std::array<int, 3>{3, 2, 2}));
  EXPECT_EQ(box.poses[1].cells, (std::array<int, 3>{2, 3, 2}));
  EXPECT_EQ(box.poses[1].voxels, 12);
  EXPECT_EQ(box.poses[1].top[0], 1);
}

TEST(VoxelCentroid, OfAnLBlockLeansToItsLeg) {
  Primitive l{PrimitiveKind::kLBlock};
  l.size = {4, 2, 4};
  l.thickness = 2;
  Result<ShapePose> pose = VoxelizePose(PrimitiveSource(l), Eigen::Matrix3d::Identity(), 2);
  ASSERT_TRUE(pose.ok());
  ASSERT_EQ(pose->voxels, 3);  // (0,0,0), (1,0,0), (0,0,1)
  const std::array<double, 3> c = VoxelCentroid(*pose);
  EXPECT_NEAR(c[0], (0.5 + 1.5 + 0.5) / 3, 1e-12);
  EXPECT_NEAR(c[2], (0.5 + 0.5 + 1.5) / 3, 1e-12);
}

}  // namespace
}  // namespace jp
