// Articles, height groups and one layer's arrangement: full layers of identical cartons reach
// the counts one can check by hand.
#include "core/planners/layered/layer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <tuple>

namespace jp::layered {
namespace {

std::vector<Article> Cartons(int n, Length l, Length w, Length h, bool may_turn = true) {
  std::vector<Article> out(n);
  for (int k = 0; k < n; ++k) out[k] = {0, k, l, w, h, may_turn, 1.0 + k};
  return out;
}

std::vector<int> All(const std::vector<Article>& a) {
  std::vector<int> out(a.size());
  std::iota(out.begin(), out.end(), 0);
  return out;
}

bool InsideAndDisjoint(const Layer& layer, Length x, Length y) {
  for (std::size_t i = 0; i < layer.boxes.size(); ++i) {
    const Rect& a = layer.boxes[i].rect;
    if (a.x < 0 || a.y < 0 || a.x + a.w > x || a.y + a.h > y) return false;
    for (std::size_t j = 0; j < i; ++j) {
      const Rect& b = layer.boxes[j].rect;
      if (a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h) return false;
    }
  }
  return true;
}

struct HandCount {
  Length pallet_x, pallet_y, carton_l, carton_w;
  bool turn_articles;
  std::size_t expected;
};

// Hand counts: 400 x 300 on 1200 x 800 turned (300 x 400): 4 x 2 = 8; as given 3 x 2 = 6 (a
// 200 strip is left). 400 x 300 on 1200 x 1000 as given: 3 x 3 = 9. 600 x 400 on 1200 x 800:
// 2 x 2 = 4. 300 x 200 on 1200 x 800: 4 x 4 = 16. 200 x 150 on 1200 x 800 turned
// (150 x 200): 8 x 4 = 32.
TEST(Layer, AFullLayerOfIdenticalCartonsReachesTheHandCount) {
  const HandCount cases[] = {
      {1200, 800, 400, 300, true, 8},   {1200, 800, 400, 300, false, 6},
      {1200, 1000, 400, 300, false, 9}, {1200, 800, 600, 400, false, 4},
      {1200, 800, 300, 200, false, 16}, {1200, 800, 200, 150, true, 32},
  };
  for (const HandCount& c : cases) {
    const std::vector<Article> cartons = Cartons(40, c.carton_l, c.carton_w, 200);
    for (int turns = 0; turns < 4; turns += 2) {  // a half turn keeps the count
      for (bool spread : {true, false}) {
        LayerShape shape;
        shape.turn_articles = c.turn_articles;
        shape.pallet_turns = turns;
        shape.spread = spread;
        const Layer layer = BuildLayer(cartons, All(cartons), c.pallet_x, c.pallet_y, shape);
        EXPECT_EQ(layer.boxes.size(), c.expected)
            << c.carton_l << "x" << c.carton_w << " on " << c.pallet_x << "x" << c.pallet_y;
        EXPECT_TRUE(InsideAndDisjoint(layer, c.pallet_x, c.pallet_y));
        EXPECT_EQ(layer.height, 200);
        EXPECT_EQ(layer.covered, static_cast<Area>(c.expected) * c.carton_l * c.carton_w);
      }
    }
  }
}

TEST(Layer, TurnedPalletsAndSplitsStayOnTheDeck) {
  const std::vector<Article> cartons = Cartons(30, 370, 230, 150);
  for (int turns = 0; turns < 4; ++turns) {
    for (Split split : {Split::kWhole, Split::kHalves, Split::kQuarters}) {
      for (bool turned : {false, true}) {
        LayerShape shape{turns, split, turned, true};
        const Layer layer = BuildLayer(cartons, All(cartons), 1200, 800, shape);
        EXPECT_FALSE(layer.boxes.empty());
        EXPECT_TRUE(InsideAndDisjoint(layer, 1200, 800)) << turns;
        for (const LayerBox& b : layer.boxes) {
          // The footprint is the carton's, one way or the other.
          EXPECT_TRUE((b.rect.w == 370 && b.rect.h == 230) || (b.rect.w == 230 && b.rect.h == 370));
        }
      }
    }
  }
}

TEST(Layer, AQuarterTurnKeepsAFootprintThatMayNotTurn) {
  // 500 x 300 that may not turn, on a pallet turned a quarter: still 500 along x.
  const std::vector<Article> cartons = Cartons(4, 500, 300, 100, false);
  LayerShape shape;
  shape.pallet_turns = 1;
  const Layer layer = BuildLayer(cartons, All(cartons), 1200, 800, shape);
  ASSERT_EQ(layer.boxes.size(), 4u);  // 2 x 2
  for (const LayerBox& b : layer.boxes) {
    EXPECT_EQ(b.rect.w, 500);
    EXPECT_EQ(b.rect.h, 300);
  }
}

TEST(Layer, SplitPartsStartAtTheCentre) {
  const std::vector<Article> one = Cartons(1, 200, 100, 100);
  LayerShape halves{0, Split::kHalves, false, false};
  const Layer h = BuildLayer(one, All(one), 1200, 800, halves);
  ASSERT_EQ(h.boxes.size(), 1u);
  EXPECT_EQ(h.boxes[0].rect, (Rect{400, 0, 200, 100}));  // left half, mirrored: at x = 600
  LayerShape quarters{0, Split::kQuarters, false, false};
  const Layer q = BuildLayer(one, All(one), 1200, 800, quarters);
  ASSERT_EQ(q.boxes.size(), 1u);
  EXPECT_EQ(q.boxes[0].rect, (Rect{400, 300, 200, 100}));  // its corner at the centre
  // Dealt out in turn: four cartons, one per quarter, all touching the centre.
  const std::vector<Article> four = Cartons(4, 200, 100, 100);
  const Layer q4 = BuildLayer(four, All(four), 1200, 800, quarters);
  ASSERT_EQ(q4.boxes.size(), 4u);
  for (const LayerBox& b : q4.boxes) {
    EXPECT_TRUE(b.rect.x + b.rect.w == 600 || b.rect.x == 600);
    EXPECT_TRUE(b.rect.y + b.rect.h == 400 || b.rect.y == 400);
  }
}

TEST(Layer, HeavyArticlesMoveTowardTheCentre) {
  const std::vector<Article> cartons = Cartons(8, 300, 400, 200);  // weights 1..8
  Layer layer = BuildLayer(cartons, All(cartons), 1200, 800, {});
  ASSERT_EQ(layer.boxes.size(), 8u);
  const Layer before = layer;
  HeavyTowardCentre(cartons, 1200, 800, layer);
  auto distance = [](const Rect& r) {
    const Length dx = 2 * r.x + r.w - 1200, dy = 2 * r.y + r.h - 800;
    return dx * dx + dy * dy;
  };
  // The same places; the heaviest (article 7) at one of the nearest.
  std::vector<Rect> a, b;
  for (const LayerBox& x : layer.boxes) a.push_back(x.rect);
  for (const LayerBox& x : before.boxes) b.push_back(x.rect);
  auto by_place = [](const Rect& p, const Rect& q) {
    return std::tie(p.x, p.y) < std::tie(q.x, q.y);
  };
  std::sort(a.begin(), a.end(), by_place);
  std::sort(b.begin(), b.end(), by_place);
  EXPECT_EQ(a, b);
  Length nearest = distance(layer.boxes[0].rect);
  for (const LayerBox& x : layer.boxes) nearest = std::min(nearest, distance(x.rect));
  for (const LayerBox& x : layer.boxes) {
    if (x.article == 7) {
      EXPECT_EQ(distance(x.rect), nearest);
    }
    if (x.article == 0) {
      EXPECT_GT(distance(x.rect), nearest);
    }
  }
}

TEST(Layer, GroupsByHeightWithinTheTolerance) {
  std::vector<Article> a = Cartons(5, 100, 100, 0);
  const Length heights[] = {200, 195, 300, 190, 150};
  for (int k = 0; k < 5; ++k) a[k].height = heights[k];
  std::vector<int> all = All(a);
  const auto exact = GroupByHeight(a, all, 0);
  EXPECT_EQ(exact.size(), 5u);
  const auto tolerant = GroupByHeight(a, all, 10);
  ASSERT_EQ(tolerant.size(), 3u);
  EXPECT_EQ(tolerant[0], std::vector<int>{2});
  EXPECT_EQ(tolerant[1], (std::vector<int>{0, 1, 3}));  // 200, 195, 190: within 10 of 200
  EXPECT_EQ(tolerant[2], std::vector<int>{4});
}

TEST(Layer, ArticlesStandUprightAsGiven) {
  InstanceBuilder b;
  b.SetBin({{1200, 800, 1000}});
  b.AddItem({"up", {400, 300, 200}, 2, 5, Rotation::kUpright});
  b.AddItem({"fixed", {400, 300, 200}, 1, 5, Rotation::kNone});
  b.AddItem({"tall", {300, 200, 1100}, 1, 5, Rotation::kAny});  // too tall upright: lies down
  const Instance in = std::move(b).Build().value();
  const std::vector<Article> a = MakeArticles(in, {{0, 0}, {0, 1}, {1, 0}, {2, 0}});
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a[1].unit, 1);
  EXPECT_TRUE(a[0].may_turn);
  EXPECT_FALSE(a[2].may_turn);
  EXPECT_EQ(a[2].height, 200);
  EXPECT_EQ(a[3].height, 200);  // the lowest allowed height that fits
}

TEST(Layer, SortsByTheVariantsKey) {
  std::vector<Article> a = Cartons(3, 100, 100, 100);
  a[0] = {0, 0, 200, 100, 100, true, 9};  // area 20000, longest 200
  a[1] = {0, 1, 150, 150, 100, true, 1};  // area 22500, longest 150
  a[2] = {0, 2, 300, 50, 100, true, 5};   // area 15000, longest 300
  std::vector<int> w = All(a);
  SortArticles(a, SortKey::kArea, w);
  EXPECT_EQ(w, (std::vector<int>{1, 0, 2}));
  SortArticles(a, SortKey::kLongest, w);
  EXPECT_EQ(w, (std::vector<int>{2, 0, 1}));
  SortArticles(a, SortKey::kWeight, w);
  EXPECT_EQ(w, (std::vector<int>{0, 2, 1}));
}

}  // namespace
}  // namespace jp::layered
