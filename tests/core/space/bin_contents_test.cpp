// BinContents: support of a candidate base, collision, and the weight of one open bin.
#include "core/space/bin_contents.h"

#include <gtest/gtest.h>

namespace jp {
namespace {

TEST(BinContents, FloorSupportsFully) {
  BinContents bin;
  EXPECT_DOUBLE_EQ(bin.SupportFraction(BoxAt({3, 3, 0}, {2, 2, 2})), 1.0);
}

TEST(BinContents, SupportIsTheBaseFractionOnTopsAtThatHeight) {
  BinContents bin;
  bin.Add(BoxAt({0, 0, 0}, {4, 10, 5}), 1.0);
  bin.Add(BoxAt({4, 0, 0}, {2, 10, 5}), 1.0);  // same top height: the overlaps add up
  EXPECT_DOUBLE_EQ(bin.SupportFraction(BoxAt({0, 0, 5}, {10, 10, 1})), 0.6);
  EXPECT_DOUBLE_EQ(bin.SupportFraction(BoxAt({2, 0, 5}, {4, 10, 1})), 1.0);
  EXPECT_DOUBLE_EQ(bin.SupportFraction(BoxAt({6, 0, 5}, {4, 10, 1})), 0.0);
  EXPECT_DOUBLE_EQ(bin.SupportFraction(BoxAt({0, 0, 4}, {4, 4, 1})), 0.0);  // no top at z = 4
}

TEST(BinContents, TouchingIsNotColliding) {
  BinContents bin;
  bin.Add(BoxAt({0, 0, 0}, {4, 4, 4}), 0);
  EXPECT_FALSE(bin.Collides(BoxAt({4, 0, 0}, {4, 4, 4})));
  EXPECT_FALSE(bin.Collides(BoxAt({0, 0, 4}, {4, 4, 4})));
  EXPECT_TRUE(bin.Collides(BoxAt({3, 3, 3}, {4, 4, 4})));
}

TEST(BinContents, KeepsBoxesAndWeight) {
  BinContents bin;
  bin.Add(BoxAt({0, 0, 0}, {1, 1, 1}), 2.5);
  bin.Add(BoxAt({1, 0, 0}, {1, 1, 1}), 1.5);
  EXPECT_EQ(bin.boxes().size(), 2u);
  EXPECT_DOUBLE_EQ(bin.weight(), 4.0);
}

TEST(BinContents, PalletFloorSupportsOnlyTheDeck) {
  BinContents pallet(Box{{0, 0, -1}, {10, 10, 0}});
  EXPECT_DOUBLE_EQ(pallet.SupportFraction(BoxAt({3, 3, 0}, {2, 2, 2})), 1.0);
  EXPECT_DOUBLE_EQ(pallet.SupportFraction(BoxAt({-1, 0, 0}, {4, 10, 2})), 0.75);
  EXPECT_DOUBLE_EQ(pallet.SupportFraction(BoxAt({9, 9, 0}, {2, 2, 2})), 0.25);
  EXPECT_DOUBLE_EQ(pallet.SupportFraction(BoxAt({-3, 0, 0}, {3, 3, 2})), 0.0);  // all off it
}

// With a reservation, collisions are the reservation's and support the real box's.
TEST(BinContentsBuffer, CollidesOnReservationsSupportsOnRealBoxes) {
  BinContents c;
  const Box real = BoxAt({1, 1, 0}, {20, 20, 10});
  c.Add(real, 1.0, BoxAt({0, 0, 0}, {22, 22, 10}));
  EXPECT_TRUE(c.Collides(BoxAt({21, 0, 0}, {5, 5, 5})));   // in the margin only
  EXPECT_FALSE(c.Collides(BoxAt({22, 0, 0}, {5, 5, 5})));  // beside the reservation
  // A base over the margin rests on nothing there: 10 x 10 of which 1 x 10 is margin.
  EXPECT_DOUBLE_EQ(c.SupportFraction(BoxAt({12, 5, 10}, {10, 10, 2})), 0.9);
  ASSERT_EQ(c.boxes().size(), 1u);
  EXPECT_EQ(c.boxes()[0].lo, real.lo);
  EXPECT_EQ(c.reservations()[0].hi, (Point{22, 22, 10}));
}

}  // namespace
}  // namespace jp
