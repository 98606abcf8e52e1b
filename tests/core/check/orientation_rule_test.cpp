#include "core/check/orientation_rule.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace jp {
namespace {

ItemType Box123(Rotation rotation, VerticalAxes vertical) {
  ItemType it;
  it.sku = "b";
  it.size = {1, 2, 3};
  it.rotation = rotation;
  it.allowed_vertical = vertical;
  return it;
}

// The checker's enumeration and the planners' AllowedOrientations agree as sets on every rule.
TEST(CheckedOrientations, MatchThePlannersEnumerationOnEveryRule) {
  for (Rotation r : {Rotation::kAny, Rotation::kUpright, Rotation::kNone}) {
    for (VerticalAxes v = 1; v <= kAnyAxisVertical; ++v) {
      for (Dims size : {Dims{1, 2, 3}, Dims{2, 2, 3}, Dims{3, 2, 3}, Dims{2, 2, 2}}) {
        ItemType it = Box123(r, v);
        it.size = size;
        std::vector<Dims> checked = CheckedOrientations(it), planned = AllowedOrientations(it);
        std::sort(checked.begin(), checked.end());
        std::sort(planned.begin(), planned.end());
        EXPECT_EQ(checked, planned) << "rotation " << static_cast<int>(r) << " vertical " << int{v};
      }
    }
  }
}

TEST(OrientationAllowed, OnlyTheListedAxesStandVerticalWithEitherYaw) {
  const ItemType x_up = Box123(Rotation::kAny, 0b001);
  EXPECT_TRUE(OrientationAllowed(x_up, {2, 3, 1}));
  EXPECT_TRUE(OrientationAllowed(x_up, {3, 2, 1}));
  EXPECT_FALSE(OrientationAllowed(x_up, {1, 2, 3}));  // z vertical
  EXPECT_FALSE(OrientationAllowed(x_up, {1, 3, 2}));  // y vertical
  EXPECT_FALSE(OrientationAllowed(x_up, {2, 2, 2}));  // not a rotation at all
  const ItemType not_x = Box123(Rotation::kAny, 0b110);
  EXPECT_EQ(CheckedOrientations(not_x).size(), 4u);
  EXPECT_FALSE(OrientationAllowed(not_x, {3, 2, 1}));
  EXPECT_TRUE(OrientationAllowed(not_x, {3, 1, 2}));
  EXPECT_TRUE(OrientationAllowed(not_x, {2, 1, 3}));
  // Equal extents: a cube-ish item whose y and z are equal may stand on x's faces either way.
  ItemType tie = Box123(Rotation::kAny, 0b100);
  tie.size = {2, 3, 3};
  EXPECT_TRUE(OrientationAllowed(tie, {3, 2, 3}));   // z (3) vertical, turned
  EXPECT_FALSE(OrientationAllowed(tie, {3, 3, 2}));  // only x (2) can be vertical so
}

}  // namespace
}  // namespace jp
