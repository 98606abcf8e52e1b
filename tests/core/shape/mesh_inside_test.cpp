#include <gtest/gtest.h>

#include "core/shape/voxelize.h"

namespace jp {
namespace {

// A cube [0, a]^3 as 12 triangles, outward-facing.
TriangleMesh Cube(double a) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) m.points.push_back({k & 1 ? a : 0, k & 2 ? a : 0, k & 4 ? a : 0});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TEST(MeshSource, ACubeMeshVoxelizesExactly) {
  Result<ShapeSource> source = MeshSource(Cube(20));
  ASSERT_TRUE(source.ok()) << source.status().message();
  EXPECT_TRUE(source->inside(Vec3(10, 10, 10)));
  EXPECT_FALSE(source->inside(Vec3(21, 10, 10)));
  Result<ShapePose> pose = VoxelizePose(*source, Eigen::Matrix3d::Identity(), 2);
  ASSERT_TRUE(pose.ok());
  EXPECT_EQ(pose->voxels, 1000);
  Result<Shape> shape = BuildShape(*source, 2);
  ASSERT_TRUE(shape.ok()) << shape.status().message();
  EXPECT_EQ(shape->poses[0].voxels, 1000);
}

TEST(MeshSource, RejectsAnOpenMesh) {
  TriangleMesh open = Cube(20);
  open.triangles.pop_back();
  EXPECT_FALSE(MeshSource(open).ok());
  TriangleMesh bad = Cube(20);
  bad.triangles[0][0] = 99;
  EXPECT_FALSE(MeshSource(bad).ok());
}

}  // namespace
}  // namespace jp
