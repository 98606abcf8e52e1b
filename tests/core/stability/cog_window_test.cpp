#include "core/stability/cog_window.h"

#include <gtest/gtest.h>

namespace jp {
namespace {

Instance PalletWith(std::optional<CogWindow> window) {
  BinType bin{{100, 100, 100}};
  bin.cog_window = window;
  ItemType item{"A", {20, 20, 20}, 10, 1.0};
  InstanceBuilder b;
  b.SetBin(bin).AddItem(item);
  return std::move(b).Build().value();
}

Placement At(Length x, Length y, Length z, int sequence) {
  Placement p;
  p.position = {x, y, z};
  p.size = {20, 20, 20};
  p.sequence = sequence;
  return p;
}

TEST(CogWindow, InsideTestsXYAndHeightFraction) {
  const CogWindow w{40, 40, 60, 60, 0.5};
  EXPECT_TRUE(InsideCogWindow(w, {50, 50, 10}, 20));
  EXPECT_TRUE(InsideCogWindow(w, {40, 60, 10}, 20));  // edges count
  EXPECT_FALSE(InsideCogWindow(w, {39.9, 50, 10}, 20));
  EXPECT_FALSE(InsideCogWindow(w, {50, 60.1, 10}, 20));
  EXPECT_FALSE(InsideCogWindow(w, {50, 50, 10.1}, 20));
}

TEST(CogWindow, NoWindowChangesNothing) {
  const Instance in = PalletWith(std::nullopt);
  PackedBin bin{{At(0, 0, 0, 0)}};
  const CogWindowFit fit = FitCogWindow(in, {1.0}, bin);
  EXPECT_FALSE(fit.mirrored_x || fit.mirrored_y);
  EXPECT_TRUE(fit.removed.empty());
  EXPECT_EQ(bin.placements[0].position, (Point{0, 0, 0}));
}

// One unit in the back-left corner, a window in the front-right quarter: mirroring in x and y
// moves it there.
TEST(CogWindow, MirrorsIntoTheWindow) {
  const Instance in = PalletWith(CogWindow{60, 60, 100, 100, 1.0});
  PackedBin bin{{At(0, 0, 0, 0), At(20, 0, 0, 1)}};
  const CogWindowFit fit = FitCogWindow(in, {1.0}, bin);
  EXPECT_TRUE(fit.mirrored_x);
  EXPECT_TRUE(fit.mirrored_y);
  EXPECT_TRUE(fit.removed.empty());
  EXPECT_EQ(bin.placements[0].position, (Point{80, 80, 0}));
  EXPECT_EQ(bin.placements[1].position, (Point{60, 80, 0}));
  EXPECT_EQ(bin.placements[1].sequence, 1);
}

TEST(CogWindow, MirrorInXOnlyWhenThatSuffices) {
  const Instance in = PalletWith(CogWindow{60, 0, 100, 100, 1.0});
  PackedBin bin{{At(0, 0, 0, 0)}};
  const CogWindowFit fit = FitCogWindow(in, {1.0}, bin);
  EXPECT_TRUE(fit.mirrored_x);
  EXPECT_FALSE(fit.mirrored_y);
  EXPECT_EQ(bin.placements[0].position, (Point{80, 0, 0}));
}

// A column of equal boxes has its CoG at half the load height, mirrored or not, and so does every
// prefix: a window asking for 0.4 keeps none of it, one asking for 0.5 all of it.
TEST(CogWindow, HeightFractionTruncatesToTheLongestFittingPrefix) {
  const Instance in = PalletWith(CogWindow{0, 0, 100, 100, 0.4});
  PackedBin bin{{At(0, 0, 0, 0), At(0, 0, 20, 1), At(0, 0, 40, 2)}};
  CogWindowFit fit = FitCogWindow(in, {1.0}, bin);
  EXPECT_EQ(fit.removed.size(), 3u);
  EXPECT_TRUE(bin.placements.empty());

  const Instance half = PalletWith(CogWindow{0, 0, 100, 100, 0.5});
  PackedBin column{{At(0, 0, 0, 0), At(0, 0, 20, 1), At(0, 0, 40, 2)}};
  fit = FitCogWindow(half, {1.0}, column);
  EXPECT_TRUE(fit.removed.empty());
  EXPECT_EQ(column.placements.size(), 3u);
}

// Two floor units on the left, then one far right: no mirror image of the three puts the CoG in
// a window around x = 25, but the first two alone do; the third is returned, sequences stay
// 0..k-1.
TEST(CogWindow, KeepsTheLongestPrefixInSequenceOrder) {
  const Instance in = PalletWith(CogWindow{15, 0, 35, 100, 1.0});
  PackedBin bin{{At(80, 0, 0, 2), At(0, 0, 0, 0), At(20, 0, 0, 1)}};
  const CogWindowFit fit = FitCogWindow(in, {1.0}, bin);
  ASSERT_EQ(fit.removed.size(), 1u);
  EXPECT_EQ(fit.removed[0].position, (Point{80, 0, 0}));
  ASSERT_EQ(bin.placements.size(), 2u);
  EXPECT_EQ(bin.placements[0].sequence, 0);
  EXPECT_EQ(bin.placements[1].sequence, 1);
}

}  // namespace
}  // namespace jp
