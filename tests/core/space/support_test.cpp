#include "core/space/support.h"

#include <gtest/gtest.h>

namespace jp {
namespace {

Placement At(Length x, Length y, Length z, Length dx, Length dy, Length dz) {
  Placement p;
  p.position = {x, y, z};
  p.size = {dx, dy, dz};
  p.support = -1;  // must be overwritten
  return p;
}

TEST(SetFinalSupport, FloorTwoSupportersAndGaps) {
  std::vector<Placement> ps = {At(0, 0, 0, 4, 10, 5),   // floor
                               At(6, 0, 0, 4, 10, 5),   // floor
                               At(4, 0, 0, 2, 10, 3),   // lower, in the gap: does not count
                               At(0, 0, 5, 10, 10, 1),  // on both 5-high tops: 80 of 100
                               At(8, 0, 6, 4, 10, 1),   // half on the slab's top
                               At(0, 0, 9, 2, 2, 1)};   // floating
  SetFinalSupport(ps);
  EXPECT_DOUBLE_EQ(ps[0].support, 1.0);
  EXPECT_DOUBLE_EQ(ps[1].support, 1.0);
  EXPECT_DOUBLE_EQ(ps[2].support, 1.0);
  EXPECT_DOUBLE_EQ(ps[3].support, 0.8);
  EXPECT_DOUBLE_EQ(ps[4].support, 0.5);
  EXPECT_DOUBLE_EQ(ps[5].support, 0.0);
}

TEST(SetFinalSupport, ItemFilledInUnderAnOverhangCounts) {
  // The planner placed the overhang first (support 0.5), then the filler under it.
  std::vector<Placement> ps = {At(0, 0, 0, 5, 10, 4), At(0, 0, 4, 10, 10, 2),
                               At(5, 0, 0, 5, 10, 4)};
  SetFinalSupport(ps);
  EXPECT_DOUBLE_EQ(ps[1].support, 1.0);
}

}  // namespace
}  // namespace jp
