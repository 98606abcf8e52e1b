// packOneItem (the N best by Eq. 3-7) and Algorithm 6's fallback orientations.
#include "core/planners/heightmap/search.h"

#include <gtest/gtest.h>

namespace jp {
namespace {

HeightmapRules Rules(double c = 1, double beta = 10) {
  return {{c, beta}, 100, 0, std::numeric_limits<double>::infinity()};
}

TEST(HeightmapSearch, EmptyBinTakesTheOrigin) {
  HeightmapBin bin = NewHeightmapBin(BinType{{10, 10, 10}}, 1, nullptr);
  const std::vector<Dims> o{{4, 3, 2}};
  auto p = PackOneItem(bin, o, 0, 0, Rules());
  ASSERT_TRUE(p);
  EXPECT_EQ(p->at, (Point{0, 0, 0}));
  EXPECT_DOUBLE_EQ(p->support, 1);
}

TEST(HeightmapSearch, CBreaksTheTieBetweenEqualHeightmapSums) {
  HeightmapBin bin = NewHeightmapBin(BinType{{10, 10, 10}}, 1, nullptr);
  PlaceInHeightmapBin(bin, BoxAt({0, 0, 0}, {10, 5, 2}), 0, 0);
  const std::vector<Dims> o{{5, 5, 2}};
  // On the slab at (0, 0, 2): 0 + (100 - 50 + 25 * 4) - 10 = 140; on the floor at (0, 5, 0):
  // 5 + (100 + 25 * 2) - 10 = 155. Same heightmap sum; c (X + Y) decides.
  auto p = PackOneItem(bin, o, 0, 0, Rules());
  ASSERT_TRUE(p);
  EXPECT_EQ(p->at, (Point{0, 0, 2}));
  // c = 0: a tie, broken toward the lowest Z.
  p = PackOneItem(bin, o, 0, 0, Rules(0));
  ASSERT_TRUE(p);
  EXPECT_EQ(p->at, (Point{0, 5, 0}));
}

TEST(HeightmapSearch, TheRatioTermPrefersFullSupport) {
  // A 4-high block over x in [0, 5); a 5 x 10 x 4 item on it at x = 0 (full support), over its
  // edge at x = 1..4 (support (5 - x) / 5) or on the floor at x = 5.
  HeightmapBin bin = NewHeightmapBin(BinType{{10, 10, 10}}, 1, nullptr);
  PlaceInHeightmapBin(bin, BoxAt({0, 0, 0}, {5, 10, 4}), 0, 0);
  const std::vector<Dims> o{{5, 10, 4}};
  auto p = PackOneItem(bin, o, 0, 0, Rules());
  ASSERT_TRUE(p);
  // On top at 0: 0 + (200 + 200) - 10 = 390; at x = 1: 1 + 400 - 8 = 393; floor: 5 + 400 - 10.
  EXPECT_EQ(p->at, (Point{0, 0, 4}));
  // With min_support 1 a candidate straddling the block's edge (x = 1..4, support < 1) is
  // dropped before ranking; the two full-support places remain.
  HeightmapRules strict = Rules();
  strict.min_support = 1;
  p = PackOneItem(bin, o, 0, 0, strict);
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->support, 1);
}

TEST(HeightmapSearch, Algorithm6FallsBackToTippedOrientations) {
  ItemType item;
  item.size = {6, 2, 5};
  item.rotation = Rotation::kAny;
  const std::vector<std::vector<Dims>> sets = OrientationSets(item);
  ASSERT_EQ(sets.size(), 2u);
  for (const Dims& d : sets[0]) EXPECT_EQ(d[2], 5);
  EXPECT_EQ(sets[1].size(), 6u);
  // A bin 4 high: no upright placement; the fallback lays the item down.
  HeightmapBin bin = NewHeightmapBin(BinType{{10, 10, 4}}, 1, nullptr);
  EXPECT_FALSE(PackOneItem(bin, sets[0], 0, 0, Rules()));
  auto p = PackWithFallback(bin, sets, 0, 0, Rules());
  ASSERT_TRUE(p);
  EXPECT_LE(p->size[2], 4);
  // Upright only: no fallback set.
  item.rotation = Rotation::kUpright;
  EXPECT_EQ(OrientationSets(item).size(), 1u);
}

TEST(HeightmapSearch, ADeadlineStopsTheSearchAndSaysSoWithoutChangingTheResultBeforeIt) {
  ItemType item;
  item.size = {6, 2, 5};
  item.rotation = Rotation::kAny;
  const std::vector<std::vector<Dims>> sets = OrientationSets(item);
  HeightmapBin bin = NewHeightmapBin(BinType{{10, 10, 4}}, 1, nullptr);
  const auto untimed = PackWithFallback(bin, sets, 0, 0, Rules());
  ASSERT_TRUE(untimed);
  bool out_of_time = true;
  const auto far =
      PackWithFallback(bin, sets, 0, 0, Rules(),
                       std::chrono::steady_clock::now() + std::chrono::hours(24), out_of_time);
  EXPECT_FALSE(out_of_time);
  ASSERT_TRUE(far);
  EXPECT_EQ(far->at, untimed->at);
  EXPECT_EQ(far->size, untimed->size);
  // Past the deadline: no placement, and the caller can tell it from "fits nowhere".
  EXPECT_FALSE(PackWithFallback(bin, sets, 0, 0, Rules(),
                                std::chrono::steady_clock::time_point::min(), out_of_time));
  EXPECT_TRUE(out_of_time);
  EXPECT_FALSE(PackOneItem(bin, sets[1], 0, 0, Rules(),
                           std::chrono::steady_clock::time_point::min(), out_of_time));
  EXPECT_TRUE(out_of_time);
  // A unit that fits nowhere, well before the deadline: nullopt without out_of_time.
  EXPECT_FALSE(PackOneItem(bin, sets[0], 0, 0, Rules(),
                           std::chrono::steady_clock::now() + std::chrono::hours(24), out_of_time));
  EXPECT_FALSE(out_of_time);
}

TEST(HeightmapSearch, WeightLimitRejects) {
  HeightmapBin bin = NewHeightmapBin(BinType{{10, 10, 10}}, 1, nullptr);
  HeightmapRules rules = Rules();
  rules.max_weight = 5;
  const std::vector<Dims> o{{1, 1, 1}};
  EXPECT_FALSE(PackOneItem(bin, o, 0, 6, rules));
  EXPECT_TRUE(PackOneItem(bin, o, 0, 5, rules));
}

}  // namespace
}  // namespace jp
