#include "core/model/shape.h"

#include <gtest/gtest.h>

#include <memory>

#include "core/model/instance.h"

namespace jp {
namespace {

// Two voxels along x at z = 0 and one over the second: cells 2 x 1 x 2.
ShapePose Step() {
  ShapePose p;
  p.cells = {2, 1, 2};
  p.occupied = {1, 1, 0, 1};  // x + 2 (y + 1 z)
  p.bottom = {0, 0};
  p.top = {0, 1};
  p.voxels = 3;
  return p;
}

TEST(ShapePose, IndexesVoxelsXFirstAndScalesItsBox) {
  const ShapePose p = Step();
  EXPECT_TRUE(p.Occupied(0, 0, 0));
  EXPECT_TRUE(p.Occupied(1, 0, 0));
  EXPECT_FALSE(p.Occupied(0, 0, 1));
  EXPECT_TRUE(p.Occupied(1, 0, 1));
  EXPECT_EQ(p.Column(1, 0), 1);
  EXPECT_EQ(p.Extent(67), (Dims{134, 67, 134}));
}

Result<Instance> WithShapes(Length voxel_a, Length voxel_b) {
  auto shaped = [](std::string sku, Length voxel) {
    auto s = std::make_shared<Shape>();
    s->voxel = voxel;
    s->poses.push_back(Step());
    ItemType item{std::move(sku), s->poses[0].Extent(voxel), 1, 0, Rotation::kNone};
    item.shape = s;
    return item;
  };
  InstanceBuilder b;
  b.SetBin({{100, 100, 100}}).AddItem(shaped("a", voxel_a)).AddItem(shaped("b", voxel_b));
  return std::move(b).Build();
}

TEST(InstanceBuilder, ShapesOfOneOrderShareTheirVoxelEdge) {
  Result<Instance> same = WithShapes(5, 5);
  ASSERT_TRUE(same.ok()) << same.status().message();
  EXPECT_TRUE(HasShapes(same->items()));
  InstanceField field;
  InstanceBuilder b;
  auto s = std::make_shared<Shape>();
  s->voxel = 5;
  s->poses.push_back(Step());
  ItemType a{"a", {10, 5, 10}, 1};
  a.shape = s;
  auto t = std::make_shared<Shape>(*s);
  t->voxel = 4;
  ItemType c{"c", {8, 4, 8}, 1};
  c.shape = t;
  b.SetBin({{100, 100, 100}}).AddItem(a).AddItem(c);
  Result<Instance> mixed = std::move(b).Build(&field);
  ASSERT_FALSE(mixed.ok());
  EXPECT_EQ(field.part, InstanceField::Part::kItemShape);
  EXPECT_EQ(field.item, 1);
  EXPECT_FALSE(HasShapes({ItemType{"box", {1, 1, 1}}}));
}

}  // namespace
}  // namespace jp
