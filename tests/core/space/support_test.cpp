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

// A pallet's floor is its deck [0, 10) x [0, 10): a base overhanging it by 2 of its 4 along x
// rests on half of itself; one on a box's top is measured on the box as ever.
TEST(SetFinalSupport, PalletFloorSupportsOnlyTheDeck) {
  const std::optional<Box> deck = Box{{0, 0, -1}, {10, 10, 0}};
  std::vector<Placement> ps = {At(-2, 0, 0, 4, 10, 5),   // x in [-2, 2): 2 of 4 on the deck
                               At(8, 8, 0, 4, 4, 5),     // a corner: 2 x 2 of 4 x 4
                               At(-2, 0, 5, 4, 10, 1)};  // on the first one's top
  SetFinalSupport(ps, deck);
  EXPECT_DOUBLE_EQ(ps[0].support, 0.5);
  EXPECT_DOUBLE_EQ(ps[1].support, 0.25);
  EXPECT_DOUBLE_EQ(ps[2].support, 1.0);
  SetFinalSupport(ps);  // no deck (a bin): the floor is under every base
  EXPECT_DOUBLE_EQ(ps[0].support, 1.0);
}

}  // namespace
}  // namespace jp
