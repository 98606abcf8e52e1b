// Eq. 2-3 and Eq. 3-7 (thesis 002) on hand-computed heightmaps.
#include "core/planners/heightmap/score.h"

#include <gtest/gtest.h>

namespace jp {
namespace {

TEST(HeightmapScore, Eq23IsCTimesXPlusYPlusTheHeightmapSum) {
  HeightMatrix updated(2, 2);
  updated << 1, 2, 3, 4;  // sum 10
  // c (X + Y) + sum = 1 * (1 + 0) + 10 = 11 (beta r = 0: Eq. 2-3).
  EXPECT_DOUBLE_EQ(HeightmapScore(updated, 1, 0, 1, 0.5, {.c = 1, .beta = 0}), 11);
  // Eq. 3-7 with beta = 10 and r = 0.5: 11 - 5 = 6.
  EXPECT_DOUBLE_EQ(HeightmapScore(updated, 1, 0, 1, 0.5, {.c = 1, .beta = 10}), 6);
  // c = 2 at (2, 3): 2 * 5 + 10 = 20.
  EXPECT_DOUBLE_EQ(HeightmapScore(updated, 2, 3, 1, 0, {.c = 2, .beta = 10}), 20);
  // Heights in cells: with 2 ticks a cell the sum is 5.
  EXPECT_DOUBLE_EQ(HeightmapScore(updated, 1, 0, 2, 0, {.c = 1, .beta = 10}), 6);
}

TEST(HeightmapScore, CuboidScoreEqualsEq23OnTheUpdatedHeightmap) {
  HeightMatrix before(3, 2);
  before << 0, 1, 2, 0, 0, 0;  // sum 3
  // A cuboid 1 x 2 cells, 3 high, at cell (1, 0): Z = 2 (Eq. B-1); H'_c row 1 becomes 5, 5.
  HeightMatrix after = before;
  after.row(1).setConstant(5);  // sum 11
  const HeightmapWeights w{.c = 1, .beta = 10};
  EXPECT_DOUBLE_EQ(HeightmapScore(after, 1, 0, 1, 0.5, w), 1 + 11 - 5);
  EXPECT_DOUBLE_EQ(CuboidScore(before.sum(), before.row(1).sum(), 1, 0, 1, 2, 2, 3, 1, 0.5, w),
                   HeightmapScore(after, 1, 0, 1, 0.5, w));
}

}  // namespace
}  // namespace jp
