// The load path's rules (core/stability/load_path.h) on the sources' worked examples: a box
// whose centre of mass is beyond its support's edge, a bridge over two boxes, and an overhanging
// stack whose lower box stands alone but not with its load (thesis, ratio method Eq. 3-6).
#include "core/stability/load_path.h"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

namespace jp {
namespace {

Box B(Length x0, Length y0, Length z0, Length x1, Length y1, Length z1) {
  return {{x0, y0, z0}, {x1, y1, z1}};
}

TEST(LoadPathTest, FloorUnitMarginIsTheDistanceToTheNearestBaseEdge) {
  const auto path = EvaluateLoadPath({B(0, 0, 0, 10, 4, 6)}, {3.0});
  ASSERT_EQ(path.size(), 1u);
  EXPECT_DOUBLE_EQ(path[0].margin, 2.0);  // centre (5, 2): 2 from y = 0 and y = 4
  EXPECT_DOUBLE_EQ(path[0].load, 0.0);
}

TEST(LoadPathTest, CentreOfMassBeyondTheSupportEdgeHasNegativeMargin) {
  // The upper box's centre x = 11 lies 1 beyond the lower box's edge x = 10.
  const auto path = EvaluateLoadPath({B(0, 0, 0, 10, 10, 10), B(6, 0, 10, 16, 10, 20)}, {5, 2});
  EXPECT_DOUBLE_EQ(path[1].margin, -1.0);
  EXPECT_DOUBLE_EQ(path[0].load, 2.0);
  // Exactly over the edge: margin 0; well inside: positive.
  EXPECT_DOUBLE_EQ(
      EvaluateLoadPath({B(0, 0, 0, 10, 10, 10), B(5, 0, 10, 15, 10, 20)}, {5, 2})[1].margin, 0.0);
  EXPECT_DOUBLE_EQ(
      EvaluateLoadPath({B(0, 0, 0, 10, 10, 10), B(2, 0, 10, 12, 10, 20)}, {5, 2})[1].margin, 3.0);
}

TEST(LoadPathTest, BridgeOverTwoBoxesIsStableAndSplitsItsWeightByContactArea) {
  // Contacts x in [5, 10] and [20, 25]: neither alone holds the centre x = 15, their hull does.
  const std::vector<Box> boxes = {B(0, 0, 0, 10, 10, 10), B(20, 0, 0, 30, 10, 10),
                                  B(5, 0, 10, 25, 10, 20)};
  const auto path = EvaluateLoadPath(boxes, {4, 4, 6});
  EXPECT_DOUBLE_EQ(path[2].margin, 5.0);  // 5 from y = 0 and y = 10, 10 from x = 5 and x = 25
  EXPECT_DOUBLE_EQ(path[0].load, 3.0);
  EXPECT_DOUBLE_EQ(path[1].load, 3.0);
  // Unequal contacts: [8, 10] (area 20) and [20, 28] (area 80) share 6 kg as 1.2 and 4.8.
  const auto uneven = EvaluateLoadPath(
      {B(0, 0, 0, 10, 10, 10), B(20, 0, 0, 30, 10, 10), B(8, 0, 10, 28, 10, 20)}, {4, 4, 6});
  EXPECT_NEAR(uneven[0].load, 1.2, 1e-12);
  EXPECT_NEAR(uneven[1].load, 4.8, 1e-12);
  EXPECT_GT(uneven[2].margin, 0);
}

TEST(LoadPathTest, OverhangingStackLowerBoxFineAloneButNotWithItsLoad) {
  // B overhangs A: its centre x = 9 is 1 inside A's edge x = 10.
  const Box a = B(0, 0, 0, 10, 10, 10), b = B(4, 0, 10, 14, 10, 20), c = B(8, 0, 20, 18, 10, 30);
  const auto alone = EvaluateLoadPath({a, b}, {1, 1});
  EXPECT_DOUBLE_EQ(alone[1].margin, 1.0);
  // C rests on B (its centre x = 13 inside B's top, margin 1), but B now carries 1 kg at
  // x = 13 (the point of the contact [8, 14] nearest C's resultant): B's resultant is at
  // x = (9 + 13) / 2 = 11, 1 beyond A's edge.
  const auto loaded = EvaluateLoadPath({a, b, c}, {1, 1, 1});
  EXPECT_DOUBLE_EQ(loaded[2].margin, 1.0);
  EXPECT_DOUBLE_EQ(loaded[1].load, 1.0);
  EXPECT_DOUBLE_EQ(loaded[1].margin, -1.0);
  EXPECT_DOUBLE_EQ(loaded[0].load, 2.0);
}

TEST(LoadPathTest, UnitTouchingNothingHasNaNMargin) {
  const auto path = EvaluateLoadPath({B(0, 0, 0, 10, 10, 10), B(20, 0, 5, 30, 10, 15)}, {1, 1});
  EXPECT_TRUE(std::isnan(path[1].margin));
  EXPECT_DOUBLE_EQ(path[0].load, 0.0);
}

TEST(LoadPathTest, LoadsSumToTheMassesAbove) {
  // Four floor boxes, a slab across all four, two boxes on the slab and one bridging them; the
  // order of the input does not matter.
  const std::vector<Box> boxes = {
      B(0, 0, 30, 12, 10, 35),  // bridge on the two upper boxes
      B(0, 0, 0, 10, 10, 10),   B(10, 0, 0, 20, 10, 10), B(0, 10, 0, 10, 20, 10),
      B(10, 10, 0, 20, 20, 10), B(0, 0, 10, 20, 20, 20),  // slab
      B(0, 0, 20, 6, 10, 30),   B(6, 0, 20, 12, 10, 30),
  };
  const std::vector<double> masses = {1.5, 10, 10, 10, 10, 8, 2, 3};
  const auto path = EvaluateLoadPath(boxes, masses);
  const double total = std::accumulate(masses.begin(), masses.end(), 0.0);
  double on_floor = 0;
  for (int i = 1; i <= 4; ++i) on_floor += masses[i] + path[i].load;
  EXPECT_NEAR(on_floor, total, 1e-9);
  EXPECT_NEAR(path[5].load, 1.5 + 2 + 3, 1e-12);
  EXPECT_NEAR(path[6].load + path[7].load, 1.5, 1e-12);
  EXPECT_NEAR(path[6].load, 1.5 * 6 / 12, 1e-12);  // contact areas 60 and 60
  EXPECT_DOUBLE_EQ(path[0].load, 0.0);
  for (const LoadPathUnit& u : path) EXPECT_GT(u.margin, 0);
}

TEST(LoadPathTest, CentreOfGravityIsMassWeighted) {
  const auto cog = CentreOfGravity({B(0, 0, 0, 10, 10, 10), B(10, 0, 0, 20, 10, 20)}, {1, 3});
  EXPECT_DOUBLE_EQ(cog[0], (5 + 3 * 15) / 4.0);
  EXPECT_DOUBLE_EQ(cog[1], 5.0);
  EXPECT_DOUBLE_EQ(cog[2], (5 + 3 * 10) / 4.0);
  const auto none = CentreOfGravity({}, {});
  EXPECT_EQ(none[0], 0);
}

// On a pallet only the deck [0, 100) x [0, 100) carries weight: a 100-wide box overhanging the
// edge x = 0 by 40 has its centre 10 inside the deck, by 60 10 beyond it (the worked example of
// a centre beyond the support's edge, with the deck's edge as the support's).
TEST(LoadPathTest, PalletDeckEdgeIsTheFloorsEdge) {
  const Box deck{{0, 0, -1}, {100, 100, 0}};
  EXPECT_DOUBLE_EQ(EvaluateLoadPath({B(-40, 0, 0, 60, 100, 50)}, {1.0}, deck)[0].margin, 10.0);
  EXPECT_DOUBLE_EQ(EvaluateLoadPath({B(-60, 0, 0, 40, 100, 50)}, {1.0}, deck)[0].margin, -10.0);
  // Without a deck (a bin) the floor is under the whole base.
  EXPECT_DOUBLE_EQ(EvaluateLoadPath({B(-60, 0, 0, 40, 100, 50)}, {1.0})[0].margin, 50.0);
  // A base entirely off the deck touches nothing.
  EXPECT_TRUE(std::isnan(EvaluateLoadPath({B(-30, 0, 0, 0, 100, 50)}, {1.0}, deck)[0].margin));
}

}  // namespace
}  // namespace jp
