// Layer stacking on pallets: full layers at the bottom, the rest above, every placement checked,
// pallets filled one after another.
#include "core/planners/layered/pallet_stack.h"

#include <gtest/gtest.h>

#include <set>

#include "core/check/checker.h"
#include "core/optimize.h"

namespace jp::layered {
namespace {

Instance Cartons(std::int64_t n, Dims carton, Dims pallet, double max_weight = 1e9,
                 StabilityLevel level = StabilityLevel::kSupport) {
  BinType bin;
  bin.size = pallet;
  bin.max_weight = max_weight;
  bin.kind = BinKind::kPallet;
  InstanceBuilder b;
  b.SetBin(bin);
  b.AddItem({"c", carton, n, 10, Rotation::kUpright});
  PackingOptions options;
  options.stability.level = level;
  b.SetOptions(options);
  return std::move(b).Build().value();
}

std::vector<Unit> UnitsOf(const Instance& in) {
  std::vector<Unit> out;
  for (int i = 0; i < static_cast<int>(in.items().size()); ++i) {
    for (std::int64_t u = 0; u < in.items()[i].quantity; ++u) out.push_back({i, u});
  }
  return out;
}

Variant Turned() {
  Variant v;
  v.shape.turn_articles = true;
  return v;
}

TEST(PalletStack, IdenticalCartonsFormFullLayersOfTheHandCount) {
  // 16 of 400 x 300 x 200 on 1200 x 800: two full layers of 8 (turned), one above the other.
  const Instance in = Cartons(16, {400, 300, 200}, {1200, 800, 1000});
  const StabilityContext ctx(in);
  const std::vector<Article> a = MakeArticles(in, UnitsOf(in));
  const auto pallets = StackPallets(ctx, a, Turned(), {}, Deadline::max());
  ASSERT_TRUE(pallets);
  ASSERT_EQ(pallets->size(), 1u);
  std::map<Length, int> per_level;
  for (const Placement& p : (*pallets)[0].placements) {
    ++per_level[p.position.z];
    EXPECT_EQ(p.support, 1.0);
  }
  EXPECT_EQ(per_level, (std::map<Length, int>{{0, 8}, {200, 8}}));
}

TEST(PalletStack, PalletsFillOneAfterAnotherUnderTheHeightLimit) {
  // 8 per layer, two layers fit 500 of height: 40 cartons need 3 pallets (16, 16, 8).
  const Instance in = Cartons(40, {400, 300, 250}, {1200, 800, 500});
  const StabilityContext ctx(in);
  const std::vector<Article> a = MakeArticles(in, UnitsOf(in));
  const auto pallets = StackPallets(ctx, a, Turned(), {}, Deadline::max());
  ASSERT_TRUE(pallets);
  ASSERT_EQ(pallets->size(), 3u);
  EXPECT_EQ((*pallets)[0].placements.size(), 16u);
  EXPECT_EQ((*pallets)[1].placements.size(), 16u);
  EXPECT_EQ((*pallets)[2].placements.size(), 8u);
  std::set<std::int64_t> units;
  for (const PackedBin& p : *pallets) {
    for (const Placement& q : p.placements) {
      EXPECT_LE(q.position.z + q.size[2], 500);
      EXPECT_TRUE(units.insert(q.unit).second);
    }
  }
  EXPECT_EQ(units.size(), 40u);
}

TEST(PalletStack, MaxWeightClosesThePallet) {
  // 10 kg each, 55 kg per pallet: 5 per pallet.
  const Instance in = Cartons(12, {400, 300, 200}, {1200, 800, 1000}, 55);
  const StabilityContext ctx(in);
  const auto pallets =
      StackPallets(ctx, MakeArticles(in, UnitsOf(in)), Turned(), {}, Deadline::max());
  ASSERT_TRUE(pallets);
  ASSERT_EQ(pallets->size(), 3u);
  for (const PackedBin& p : *pallets) EXPECT_LE(p.placements.size(), 5u);
}

TEST(PalletStack, APassedDeadlineGivesNoPlan) {
  const Instance in = Cartons(12, {400, 300, 200}, {1200, 800, 1000});
  const StabilityContext ctx(in);
  const Deadline past = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  EXPECT_FALSE(StackPallets(ctx, MakeArticles(in, UnitsOf(in)), Turned(), {}, past));
}

TEST(PalletStack, TheRestAboveFullLayersIsSupported) {
  // 11 cartons: a full layer of 8 and 3 left, which form the last layer on top of it (or go to
  // Jampack); either way every unit is placed on one pallet, supported.
  const Instance in = Cartons(11, {400, 300, 200}, {1200, 800, 1000}, 1e9, StabilityLevel::kCom);
  const StabilityContext ctx(in);
  for (bool jampack_rest : {false, true}) {
    for (bool centre : {false, true}) {
      Variant v = Turned();
      v.jampack_rest = jampack_rest;
      v.centre_rest = centre;
      const auto pallets = StackPallets(ctx, MakeArticles(in, UnitsOf(in)), v, {}, Deadline::max());
      ASSERT_TRUE(pallets);
      ASSERT_EQ(pallets->size(), 1u);
      EXPECT_EQ((*pallets)[0].placements.size(), 11u);
      Solution s;
      s.bins = *pallets;
      for (int k = 0; k < 11; ++k) s.bins[0].placements[k].sequence = k;  // strict: as placed
      // Only geometry and support here; Optimize adds the figures CheckPlan compares.
      for (const Placement& p : s.bins[0].placements) EXPECT_GE(p.support, 0.75);
    }
  }
}

}  // namespace
}  // namespace jp::layered

namespace jp::layered {
namespace {

TEST(PalletStack, LayersMayUseTheAllowedOverhang) {
  // 433 x 433 cartons: the deck 1200 x 800 holds 2 x 1 of them; with 50 of overhang per side
  // (1300 x 900) 3 x 2.
  BinType bin;
  bin.size = {1200, 800, 1000};
  bin.kind = BinKind::kPallet;
  bin.overhang = {50, 50};
  InstanceBuilder b;
  b.SetBin(bin);
  b.AddItem({"c", {433, 433, 200}, 6, 10, Rotation::kUpright});
  const Instance in = std::move(b).Build().value();
  const StabilityContext ctx(in);
  const std::vector<Article> a = MakeArticles(in, UnitsOf(in));
  Variant on_deck;
  const auto deck = StackPallets(ctx, a, on_deck, {}, Deadline::max());
  ASSERT_TRUE(deck);
  Variant over;
  over.use_overhang = true;
  const auto beyond = StackPallets(ctx, a, over, {}, Deadline::max());
  ASSERT_TRUE(beyond);
  ASSERT_EQ(beyond->size(), 1u);
  int on_floor = 0;
  for (const Placement& p : (*beyond)[0].placements) {
    EXPECT_GE(p.position.x, -50);
    EXPECT_GE(p.position.y, -50);
    EXPECT_LE(p.position.x + p.size[0], 1250);
    EXPECT_LE(p.position.y + p.size[1], 850);
    on_floor += p.position.z == 0;
  }
  EXPECT_EQ(on_floor, 6);
  int deck_floor = 0;
  for (const Placement& p : (*deck)[0].placements) deck_floor += p.position.z == 0;
  EXPECT_LT(deck_floor, 6);
}

}  // namespace
}  // namespace jp::layered
