// The planners' unit order: larger base area first, then lower height, otherwise as given.
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/planners/planner.h"

namespace jp {
namespace {

TEST(UnitOrder, LargerBaseFirstThenLowerThenStable) {
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}});
  b.AddItem({"a", {2, 2, 5}, 2, 0, Rotation::kNone});  // base 4, height 5
  b.AddItem({"b", {3, 3, 1}, 1, 0, Rotation::kNone});  // base 9
  b.AddItem({"c", {2, 2, 1}, 1, 0, Rotation::kNone});  // base 4, height 1
  b.AddItem({"d", {4, 1, 3}, 1, 0, Rotation::kNone});  // base 4, height 3
  b.SetOptions({.sort_items = false});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok()) << in.status().ToString();
  std::vector<Unit> units = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {0, 1}};
  SortByBaseAreaThenHeight(*in, units);
  std::vector<std::string> order;
  for (const Unit& u : units) {
    order.push_back(in->items()[u.item].sku + std::to_string(u.unit));
  }
  EXPECT_EQ(order, (std::vector<std::string>{"b0", "c0", "d0", "a0", "a1"}));
}

TEST(UnitOrder, PickClassFirstUnclassedBeforeClassOne) {
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}});
  b.AddItem({.sku = "small3", .size = {1, 1, 1}, .pick_class = 3});
  b.AddItem({.sku = "big1", .size = {5, 5, 1}, .pick_class = 1});
  b.AddItem({.sku = "small0", .size = {1, 1, 1}});
  b.AddItem({.sku = "big2", .size = {6, 6, 1}, .pick_class = 2});
  b.AddItem({.sku = "mid1", .size = {3, 3, 1}, .pick_class = 1});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok()) << in.status().ToString();
  std::vector<Unit> units = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}};
  SortByBaseAreaThenHeight(*in, units);
  std::vector<std::string> order;
  for (const Unit& u : units) order.push_back(in->items()[u.item].sku);
  EXPECT_EQ(order, (std::vector<std::string>{"small0", "big1", "mid1", "big2", "small3"}));
}

}  // namespace
}  // namespace jp
