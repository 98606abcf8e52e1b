// The variants and the ranking of plans.
#include "core/planners/layered/variants.h"

#include <gtest/gtest.h>

#include <set>

namespace jp::layered {
namespace {

TEST(Variants, EveryFamilyMultipliesAndNamesAreUnique) {
  LayeredParams all;
  const std::vector<Variant> v = EnumerateVariants(all);
  // 3 splits x 4 turns x 2 article turns x 3 sorts x (layers: 2 heavy x 2 spread x 2 cross x
  // 2 centre, Jampack rest: 2 x 2 x 2) + the whole-order Jampack.
  EXPECT_EQ(v.size(), 3u * 4 * 2 * 3 * (16 + 8) + 1);
  std::set<std::string> names;
  for (const Variant& x : v) EXPECT_TRUE(names.insert(x.Name()).second) << x.Name();
  EXPECT_EQ(v[0].Name(), "area,turn0,whole,articles-as-given,layers,spread");
  EXPECT_EQ(v[1].Name(), "jampack-whole-order");

  LayeredParams none;
  none.variants = 0;
  none.whole_order_jampack = false;
  const std::vector<Variant> one = EnumerateVariants(none);
  ASSERT_EQ(one.size(), 1u);  // the paper's plain layering
  EXPECT_EQ(one[0].Name(), "area,turn0,whole,articles-as-given,layers,spread");

  LayeredParams turns;
  turns.variants = kLayeredRotatePallet | kLayeredSortWeight;
  turns.whole_order_jampack = false;
  EXPECT_EQ(EnumerateVariants(turns).size(), 4u);  // weight only, four turns
}

TEST(Variants, FewerPalletsFirstThenTheMeanScore) {
  EXPECT_TRUE((PlanRank{1, 50}).BetterThan({2, 99}));
  EXPECT_TRUE((PlanRank{2, 80}).BetterThan({2, 79}));
  EXPECT_FALSE((PlanRank{2, 80}).BetterThan({2, 80}));
}

TEST(Variants, RankPlanScoresEveryPallet) {
  InstanceBuilder b;
  BinType bin;
  bin.size = {1000, 1000, 1000};
  bin.kind = BinKind::kPallet;
  b.SetBin(bin);
  b.AddItem({"c", {1000, 1000, 500}, 2, 10, Rotation::kUpright});
  const Instance in = std::move(b).Build().value();
  PackedBin one;
  one.placements.push_back({0, 0, {0, 0, 0}, {1000, 1000, 500}});
  // A full-deck box: overhang, density, overlap, cog height and offset all 1; connections
  // below 1 of 3: score 100 x (5 + 1/3) / 6.
  const PlanRank r = RankPlan(in, {one, one});
  EXPECT_EQ(r.pallets, 2u);
  EXPECT_NEAR(r.mean_score, 100 * (5 + 1.0 / 3) / 6, 1e-9);
}

}  // namespace
}  // namespace jp::layered
