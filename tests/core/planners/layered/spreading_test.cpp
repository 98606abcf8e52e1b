// The spreading step: what spreading.h guarantees, on hand cases and on random trees.
#include "core/planners/layered/spreading.h"

#include <gtest/gtest.h>

#include <random>

namespace jp::layered {
namespace {

bool Disjoint(const Rect& a, const Rect& b) {
  return a.x + a.w <= b.x || b.x + b.w <= a.x || a.y + a.h <= b.y || b.y + b.h <= a.y;
}

TEST(Spreading, RowsGoToTheTopAndBottomEdgesWithTheGapBetween) {
  // Six 400 x 300 on 1200 x 800: two full rows, 200 left below them.
  GuillotineTree t(1200, 800);
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(t.Insert(400, 300, false));
  const std::vector<Rect> s = Spread(t);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(s[k], (Rect{400 * k, 0, 400, 300})) << k;
  for (int k = 3; k < 6; ++k) EXPECT_EQ(s[k], (Rect{400 * (k - 3), 500, 400, 300})) << k;
}

TEST(Spreading, ColumnsSpanTheRowWithEqualGaps) {
  // Three 300 wide in 1000: gaps of 50, the last at the right edge.
  GuillotineTree t(1000, 400);
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(t.Insert(300, 400, false));
  const std::vector<Rect> s = Spread(t);
  EXPECT_EQ(s[0].x, 0);
  EXPECT_EQ(s[1].x, 350);
  EXPECT_EQ(s[2].x, 700);
  // A remainder goes one tick each to the first gaps: 1001 wide -> gaps 51, 50.
  GuillotineTree odd(1001, 400);
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(odd.Insert(300, 400, false));
  const std::vector<Rect> o = Spread(odd);
  EXPECT_EQ(o[1].x, 351);
  EXPECT_EQ(o[2].x, 701);
}

TEST(Spreading, AColumnsStackMovesWithIt) {
  GuillotineTree t(1000, 400);
  ASSERT_TRUE(t.Insert(500, 400, false));  // the row: band 400
  ASSERT_TRUE(t.Insert(300, 200, false));  // column at 500
  ASSERT_TRUE(t.Insert(300, 200, false));  // its stack at (500, 200)
  const std::vector<Rect> s = Spread(t);
  // Two columns (500 and 300 wide) over 1000: the second at the right edge, its stack with it.
  EXPECT_EQ(s[0], (Rect{0, 0, 500, 400}));
  EXPECT_EQ(s[1], (Rect{700, 0, 300, 200}));
  EXPECT_EQ(s[2], (Rect{700, 200, 300, 200}));
}

TEST(Spreading, ASingleRowOrColumnStaysAtTheCorner) {
  GuillotineTree t(1000, 1000);
  ASSERT_TRUE(t.Insert(300, 300, false));
  EXPECT_EQ(Spread(t)[0], (Rect{0, 0, 300, 300}));
}

// The guarantees on random layers: disjoint, inside, rows of two or more columns touch both
// x edges, two or more rows touch both y edges.
TEST(Spreading, GuaranteesHoldOnRandomLayers) {
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 500; ++trial) {
    const Length w = 300 + static_cast<Length>(rng() % 1000),
                 h = 300 + static_cast<Length>(rng() % 1000);
    GuillotineTree t(w, h);
    for (int k = 0; k < 40; ++k) {
      t.Insert(20 + static_cast<Length>(rng() % 300), 20 + static_cast<Length>(rng() % 300),
               rng() % 2 == 0);
    }
    const std::vector<Rect> s = Spread(t);
    ASSERT_EQ(s.size(), t.placed().size());
    Length max_y = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_EQ(s[i].w, t.placed()[i].w);
      EXPECT_EQ(s[i].h, t.placed()[i].h);
      EXPECT_GE(s[i].x, 0);
      EXPECT_GE(s[i].y, 0);
      EXPECT_LE(s[i].x + s[i].w, w);
      EXPECT_LE(s[i].y + s[i].h, h);
      max_y = std::max(max_y, s[i].y + s[i].h);
      for (std::size_t j = 0; j < i; ++j) ASSERT_TRUE(Disjoint(s[i], s[j])) << trial;
    }
    // Rows: the root's chain of row nodes.
    int rows = 0;
    for (int n = 0; n >= 0 && t.nodes()[n].placed >= 0; n = t.nodes()[n].below) {
      ++rows;
      int columns = 0;
      Length right_end = 0;
      for (int c = n; c >= 0 && t.nodes()[c].placed >= 0; c = t.nodes()[c].right) {
        ++columns;
        right_end = s[t.nodes()[c].placed].x + s[t.nodes()[c].placed].w;
      }
      EXPECT_EQ(s[t.nodes()[n].placed].x, 0);
      if (columns >= 2) {
        EXPECT_EQ(right_end, w) << trial;
      }
    }
    if (rows >= 2) {
      EXPECT_EQ(max_y, h) << trial;
    }
  }
}

}  // namespace
}  // namespace jp::layered
