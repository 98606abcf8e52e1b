// The paper's guillotine tree: insertion at the most upper-left empty leaf, splitting right and
// below (rows first, then columns within a row).
#include "core/planners/layered/guillotine.h"

#include <gtest/gtest.h>

namespace jp::layered {
namespace {

TEST(Guillotine, FillsARowLeftToRightThenStartsTheNextBelow) {
  GuillotineTree t(1000, 600);
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(t.Insert(400, 300, false)) << k;
  // Two per row (the third would reach 1200), two rows; the fifth fits nowhere.
  EXPECT_FALSE(t.Insert(400, 300, false));
  ASSERT_EQ(t.placed().size(), 4u);
  EXPECT_EQ(t.placed()[0], (Rect{0, 0, 400, 300}));
  EXPECT_EQ(t.placed()[1], (Rect{400, 0, 400, 300}));
  EXPECT_EQ(t.placed()[2], (Rect{0, 300, 400, 300}));
  EXPECT_EQ(t.placed()[3], (Rect{400, 300, 400, 300}));
  EXPECT_EQ(t.covered(), 4 * 400 * 300);
}

TEST(Guillotine, TheRootSplitsIntoTheRestOfItsRowAndTheRestBelow) {
  GuillotineTree t(1000, 600);
  ASSERT_TRUE(t.Insert(400, 200, false));
  const auto& root = t.nodes()[0];
  ASSERT_GE(root.right, 0);
  ASSERT_GE(root.below, 0);
  EXPECT_EQ(t.nodes()[root.right].region, (Rect{400, 0, 600, 200}));  // the row's band
  EXPECT_FALSE(t.nodes()[root.right].row);
  EXPECT_EQ(t.nodes()[root.below].region, (Rect{0, 200, 1000, 400}));  // the next row
  EXPECT_TRUE(t.nodes()[root.below].row);
}

TEST(Guillotine, ASmallerRectangleStacksUnderAShorterOneInItsRow) {
  GuillotineTree t(1000, 600);
  ASSERT_TRUE(t.Insert(500, 400, false));  // the row's band is 400 high
  ASSERT_TRUE(t.Insert(300, 200, false));  // (500, 0)
  ASSERT_TRUE(t.Insert(300, 200, false));
  EXPECT_EQ(t.placed()[1], (Rect{500, 0, 300, 200}));
  // The column under (500, 0) is 300 wide and 200 high: the most upper-left leaf that holds a
  // 300 x 200 (the rest of the band at x = 800 is only 200 wide).
  EXPECT_EQ(t.placed()[2], (Rect{500, 200, 300, 200}));
  // A column's stack is no wider than its top rectangle: 200 x 100 goes right of it, in the band.
  ASSERT_TRUE(t.Insert(200, 100, false));
  EXPECT_EQ(t.placed()[3], (Rect{800, 0, 200, 100}));
}

TEST(Guillotine, TurnsARectangleOnlyWhenAllowedAndOnlyThenItFits) {
  GuillotineTree t(300, 500);
  EXPECT_FALSE(t.Insert(400, 200, false));
  const auto at = t.Insert(400, 200, true);
  ASSERT_TRUE(at);
  EXPECT_EQ(t.placed()[*at], (Rect{0, 0, 200, 400}));
  // Fits as given: not turned.
  const auto next = t.Insert(100, 50, true);
  ASSERT_TRUE(next);
  EXPECT_EQ(t.placed()[*next].w, 100);
}

TEST(Guillotine, EmptySliversAreNotNodes) {
  GuillotineTree t(400, 300);
  ASSERT_TRUE(t.Insert(400, 300, false));  // exactly the area: no children
  EXPECT_EQ(t.nodes().size(), 1u);
  EXPECT_FALSE(t.Insert(1, 1, true));
}

}  // namespace
}  // namespace jp::layered
