// Eq. B-1 and Eq. B-2 (thesis 002, Appendix B-1) on hand-computed heightmaps, and the grid.
#include "core/planners/heightmap/height_grid.h"

#include <gtest/gtest.h>

namespace jp {
namespace {

HeightMatrix Matrix(std::initializer_list<std::initializer_list<Length>> rows) {
  HeightMatrix m(rows.size(), rows.begin()->size());
  Eigen::Index i = 0;
  for (const auto& row : rows) {
    Eigen::Index j = 0;
    for (Length v : row) m(i, j++) = v;
    ++i;
  }
  return m;
}

// H_c, 4 x 3 cells ([x][y]); an item whose bottom-up heightmap H_b is not flat.
const HeightMatrix kContainer = Matrix({{0, 1, 2}, {3, 0, 1}, {2, 2, 0}, {0, 0, 5}});
const HeightMatrix kBottom = Matrix({{0, 1}, {2, 0}});

TEST(HeightGrid, EqB1IsTheLowestCollisionFreeZ) {
  // At (1, 0): max(3-0, 0-1, 2-2, 2-0) = 3.
  EXPECT_EQ(LowestCollisionFreeZ(kContainer, kBottom, 1, 0), 3);
  // At (2, 1): max(2-0, 0-1, 0-2, 5-0) = 5.
  EXPECT_EQ(LowestCollisionFreeZ(kContainer, kBottom, 2, 1), 5);
  // At (0, 0): max(0-0, 1-1, 3-2, 0-0) = 1: the item's raised corner clears the 1 under it.
  EXPECT_EQ(LowestCollisionFreeZ(kContainer, kBottom, 0, 0), 1);
  // A flat bottom (a cuboid): the highest cell under the footprint.
  EXPECT_EQ(LowestCollisionFreeZ(kContainer, HeightMatrix::Zero(2, 2), 0, 1), 2);
}

TEST(HeightGrid, EqB2RaisesTheFootprintToTheItemsTop) {
  HeightMatrix h = kContainer;
  // H_t at Z = 3 on (1, 0): max(H_t + 3, H_c) = [[5, 6], [4, 4]]; the other cells stay.
  RaiseHeightmap(h, Matrix({{2, 3}, {1, 1}}), 1, 0, 3);
  EXPECT_EQ(h, Matrix({{0, 1, 2}, {5, 6, 1}, {4, 4, 0}, {0, 0, 5}}));
  // A cell already higher than the item's top keeps its height.
  RaiseHeightmap(h, Matrix({{1}}), 3, 2, 0);
  EXPECT_EQ(h(3, 2), 5);
}

TEST(HeightGrid, CellsPositionsAndConservativeAdd) {
  HeightGrid grid({5, 4, 10}, 2);
  EXPECT_EQ(grid.cells(0), 3);  // the last column is cut by the wall at 5
  EXPECT_EQ(grid.cells(1), 2);
  EXPECT_EQ(grid.Positions(0, 2), 2);  // x = 0, 2 (4 + 2 > 5)
  EXPECT_EQ(grid.Positions(0, 5), 1);
  EXPECT_EQ(grid.Positions(0, 6), 0);
  EXPECT_EQ(grid.CellsFor(3), 2);
  // A box over part of two cells raises both: whatever sits there is below their height.
  grid.Add(BoxAt({1, 0, 0}, {2, 2, 7}));
  EXPECT_EQ(grid.heights(), Matrix({{7, 0}, {7, 0}, {0, 0}}));
  EXPECT_EQ(grid.LowestZ(0, 0, 1, 2), 7);
  EXPECT_EQ(grid.LowestZ(2, 0, 1, 2), 0);
}

TEST(HeightGrid, AutoResolutionIsTheGcdUnlessTheGridGetsTooFine) {
  // The thesis's container in mm with items of 10, 4 and 6 mm edges: gcd 2, 250 x 170 cells,
  // more than kAutoHeightmapCells: coarsened to ceil(500 / 100) = 5.
  EXPECT_EQ(AutoResolution({500, 340, 160}, {{10, 4, 6}}), 5);
  EXPECT_EQ(AutoResolution({50, 34, 16}, {{10, 4, 6}}), 2);
  EXPECT_EQ(AutoResolution({60, 40, 16}, {{20, 10, 30}}), 10);
  // A grid asked finer than kMaxHeightmapCells a side is coarsened.
  EXPECT_EQ(HeightGrid({4000, 10, 10}, 1).resolution(), 10);
}

}  // namespace
}  // namespace jp
