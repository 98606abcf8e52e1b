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

}  // namespace
}  // namespace jp
