#include "core/check/voxel_check.h"

#include <gtest/gtest.h>

#include <memory>

#include <Eigen/Geometry>

#include "core/shape/voxelize.h"

namespace jp {
namespace {

// An L lying on its foot: voxels (0..2, 0, 0) and (0, 0, 1..2): 3 x 1 x 3 voxels of 2 ticks.
std::shared_ptr<const Shape> LShape() {
  Primitive l{PrimitiveKind::kLBlock};
  l.size = {6, 2, 6};
  l.thickness = 2;
  Shape s;
  s.kind = "l-block";
  s.voxel = 2;
  Result<ShapePose> pose = VoxelizePose(PrimitiveSource(l), Eigen::Matrix3d::Identity(), 2);
  EXPECT_TRUE(pose.ok());
  s.poses.push_back(*pose);
  // Turned 180 degrees about y: the foot on top, pointing -x: voxels (0..2, 0, 2), (2, 0, 0..1).
  Result<ShapePose> turned = VoxelizePose(
      PrimitiveSource(l), Eigen::AngleAxisd(M_PI, Vec3::UnitY()).toRotationMatrix(), 2);
  EXPECT_TRUE(turned.ok());
  s.poses.push_back(*turned);
  return std::make_shared<const Shape>(std::move(s));
}

Instance Order(StabilityLevel level = StabilityLevel::kSupport) {
  ItemType l{"L", {6, 2, 6}, 3, 1, Rotation::kNone};
  l.shape = LShape();
  PackingOptions options;
  options.min_support = 0.5;
  options.stability.level = level;
  InstanceBuilder builder;
  builder.SetBin({{12, 2, 12}}).AddItem(l).SetOptions(options);
  Result<Instance> in = std::move(builder).Build();
  EXPECT_TRUE(in.ok()) << in.status().message();
  return std::move(in).value();
}

class Sink : public ViolationSink {
 public:
  bool full() const override { return false; }
  void Add(Violation v) override { found.push_back(v.message); }
  std::vector<std::string> found;
};

std::vector<std::string> Check(const Instance& in, const PackedBin& bin) {
  Sink sink;
  const std::vector<double> masses(in.items().size(), 1.0);
  CheckVoxelBin(in, masses, 0, bin, {INFINITY, INFINITY}, sink);
  return sink.found;
}

TEST(CheckVoxelBin, NestedLsShareTheirBoxesButNoVoxel) {
  const Instance in = Order();
  // The upright L at x = 0; the turned one at x = 2: its post at x = 6..8 on the floor, its
  // arm over the first L's foot at z = 4..6, over x = 2..8. Boxes [0,6) and [2,8) overlap.
  Placement a{0, 0, {0, 0, 0}, {6, 2, 6}, 0, 1.0};
  Placement b{0, 1, {2, 0, 0}, {6, 2, 6}, 1, 1.0};
  b.pose = 1;
  EXPECT_TRUE(Check(in, {{a, b}}).empty()) << Check(in, {{a, b}}).front();
  // Two ticks further left the turned post (x = 4..6, z = 0..4) cuts into the upright foot.
  b.position = {0, 0, 0};
  const std::vector<std::string> found = Check(in, {{a, b}});
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found.front(), "overlaps (voxels)");
}

TEST(CheckVoxelBin, SupportCountsBaseVoxelsOnTops) {
  const Instance in = Order();
  Placement a{0, 0, {0, 0, 0}, {6, 2, 6}, 0, 1.0};
  // A second upright L on the first one's foot top (z = 2) at x = 2: its base voxels x = 2..8,
  // of which x = 2..6 lie on the foot's top (2 of 3), x = 6..8 on nothing.
  Placement b{0, 1, {2, 0, 2}, {6, 2, 6}, 1, 2.0 / 3};
  EXPECT_TRUE(Check(in, {{a, b}}).empty()) << Check(in, {{a, b}}).front();
  b.support = 1.0;
  const std::vector<std::string> found = Check(in, {{a, b}});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NE(found.front().find("declares support 1"), std::string::npos);
  // Unsupported in the air.
  Placement c{0, 2, {6, 0, 6}, {6, 2, 6}, 2, 0.0};
  EXPECT_EQ(Check(in, {{c}}).size(), 1u);  // below min_support 0.5
}

TEST(CheckVoxelBin, ComNeedsTheCentroidOverTheContacts) {
  const Instance in = Order(StabilityLevel::kCom);
  // The turned L alone on the floor: its one contact is its post (x = 4..6), its centroid at
  // x = 2 (0.5 + 1.5 + 2.5 + 2.5 + 2.5) / 5 = 3.8, left of the post: it tips.
  Placement b{0, 0, {0, 0, 0}, {6, 2, 6}, 0, 1.0};
  b.pose = 1;
  const std::vector<std::string> found = Check(in, {{b}});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NE(found.front().find("centre of mass"), std::string::npos);
  Placement a{0, 1, {0, 0, 0}, {6, 2, 6}, 0, 1.0};
  EXPECT_TRUE(Check(in, {{a}}).empty());  // the upright L: centroid over its foot
}

TEST(CheckVoxelBin, AUnitUnderAnotherMustComeFirst) {
  const Instance in = Order();
  Placement a{0, 0, {0, 0, 0}, {6, 2, 6}, 1, 1.0};
  Placement b{0, 1, {2, 0, 2}, {6, 2, 6}, 0, 2.0 / 3};
  const std::vector<std::string> found = Check(in, {{a, b}});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NE(found.front().find("but lies above"), std::string::npos);
}

TEST(VoxelPoseProblem, PoseIndexAndSizeMustMatchTheModel) {
  const Instance in = Order();
  Placement p{0, 0, {0, 0, 0}, {6, 2, 6}};
  EXPECT_EQ(VoxelPoseProblem(in, p), "");
  p.pose = 2;
  EXPECT_NE(VoxelPoseProblem(in, p), "");
  p.pose = 0;
  p.size = {6, 2, 4};
  EXPECT_NE(VoxelPoseProblem(in, p), "");
}

}  // namespace
}  // namespace jp
