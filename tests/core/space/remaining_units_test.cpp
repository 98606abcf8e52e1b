// RemainingUnits: the smallest edge and volume over the units still to place.
#include "core/space/remaining_units.h"

#include <cstdint>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace jp {
namespace {

TEST(RemainingUnits, BoundsAreOverTheSuffixOfThePlacementOrder) {
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}});
  b.AddItem({"small", {1, 2, 3}, 1, 0, Rotation::kAny});
  b.AddItem({"big", {4, 5, 6}, 1, 0, Rotation::kAny});
  b.SetOptions({.sort_items = false});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok()) << in.status().ToString();
  ASSERT_EQ(in->items()[0].sku, "small");
  RemainingUnits remaining(*in, {{0, 0}, {1, 0}});
  EXPECT_EQ(remaining.min_edge(0), 1);
  EXPECT_EQ(static_cast<std::int64_t>(remaining.min_volume(0)), 6);
  EXPECT_EQ(remaining.min_edge(1), 4);
  EXPECT_EQ(static_cast<std::int64_t>(remaining.min_volume(1)), 120);
  // Past the last unit nothing remains: no box is small enough to keep.
  EXPECT_GT(remaining.min_edge(2), kMaxTicks);
}

}  // namespace
}  // namespace jp
