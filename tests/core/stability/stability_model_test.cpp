// The planners' candidate filter (core/stability/stability_model.h): each rule on its own, the
// sources' worked examples at kCom, and the incremental load path against EvaluateLoadPath.
#include "core/stability/stability_model.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/stability/load_path.h"

namespace jp {
namespace {

Box B(Length x0, Length y0, Length z0, Length x1, Length y1, Length z1) {
  return {{x0, y0, z0}, {x1, y1, z1}};
}

// Items: 0 plain (mass 1), 1 max_load 5 (mass 4), 2 unstackable (mass 2), 3..5 pick classes 1, 2,
// 3, 6 plain (mass 2).
Instance Rules(StabilityLevel level, Length com_margin = 0, double lateral_g = 0) {
  InstanceBuilder b;
  b.SetBin({{100, 100, 100}});
  b.AddItem({.sku = "plain", .size = {10, 10, 10}, .quantity = 10, .weight = 1});
  b.AddItem({.sku = "weak", .size = {10, 10, 10}, .quantity = 10, .weight = 4, .max_load = 5});
  b.AddItem({.sku = "top-only", .size = {10, 10, 10}, .weight = 2, .stackable = false});
  for (int c = 1; c <= 3; ++c) {
    b.AddItem(
        {.sku = "class" + std::to_string(c), .size = {10, 10, 10}, .weight = 1, .pick_class = c});
  }
  b.AddItem({.sku = "heavy", .size = {10, 10, 10}, .quantity = 10, .weight = 2});
  PackingOptions o;
  o.stability = {.level = level, .com_margin = com_margin, .lateral_g = lateral_g};
  b.SetOptions(o);
  return std::move(b).Build().value();
}

TEST(StabilityContextTest, MassesLevelsAndSharedCounters) {
  const Instance in = Rules(StabilityLevel::kCom);
  const StabilityContext context(in);
  EXPECT_TRUE(context.strict());
  EXPECT_TRUE(context.load_limits());
  EXPECT_DOUBLE_EQ(context.mass(1), 4.0);
  EXPECT_EQ(context.level(), StabilityLevel::kCom);
  const StabilityContext lower = context.WithLevel(StabilityLevel::kSupport);
  EXPECT_EQ(lower.level(), StabilityLevel::kSupport);
  lower.Count({2, 0.5});
  context.Count({1, 0.25});
  EXPECT_EQ(context.stats().lp_solves, 3);
  EXPECT_NEAR(context.stats().lp_seconds, 0.75, 1e-9);
}

// A search screens at com without a lateral load, and with the tipping bound alone (no LP) under
// one: a free 10 x 10 column of equal boxes tips at 0.2 g once 5 + 0.2 x its centre's height
// exceeds 10, so five boxes stand (5 + 0.2 x 25) and the sixth is refused, without an LP.
TEST(StabilityContextTest, ScreeningUsesTheTippingBoundUnderALateralLoad) {
  const Instance still = Rules(StabilityLevel::kEquilibrium);
  const StabilityContext calm(still);
  EXPECT_EQ(calm.Screening().level(), StabilityLevel::kCom);
  EXPECT_FALSE(calm.Screening().bound_only());

  const Instance shaken = Rules(StabilityLevel::kEquilibrium, 0, 0.2);
  const StabilityContext context(shaken);
  const StabilityContext screening = context.Screening();
  EXPECT_EQ(screening.level(), StabilityLevel::kEquilibrium);
  EXPECT_TRUE(screening.bound_only());
  EXPECT_FALSE(screening.WithLevel(StabilityLevel::kEquilibrium).bound_only());
  BinStability bin(&screening);
  for (Length z = 0; z < 50; z += 10) {
    ASSERT_TRUE(bin.Admits(B(0, 0, z, 10, 10, z + 10), 0)) << z;
    bin.Add(B(0, 0, z, 10, 10, z + 10), 0);
  }
  EXPECT_FALSE(bin.Admits(B(0, 0, 50, 10, 10, 60), 0));
  EXPECT_EQ(context.stats().lp_solves, 0);
}

TEST(BinStabilityTest, NotStrictAdmitsAnything) {
  InstanceBuilder b;
  b.SetBin({{100, 100, 100}});
  b.AddItem({.sku = "a", .size = {10, 10, 10}, .quantity = 3});
  const Instance in = std::move(b).Build().value();
  const StabilityContext context(in);
  ASSERT_FALSE(context.strict());
  BinStability bin(&context);
  bin.Add(B(0, 0, 50, 10, 10, 60), 0);
  EXPECT_TRUE(bin.Admits(B(0, 0, 0, 10, 10, 10), 0));  // below a floating box: no rule applies
  EXPECT_TRUE(BinStability(nullptr).Admits(B(0, 0, 5, 10, 10, 15), 0));
}

TEST(BinStabilityTest, NothingPlacedMayLieInThePrismAbove) {
  const Instance in = Rules(StabilityLevel::kSupport);
  const StabilityContext context(in);
  BinStability bin(&context);
  bin.Add(B(0, 0, 0, 10, 10, 10), 0);
  bin.Add(B(5, 0, 10, 15, 10, 20), 0);                   // overhangs x in [10, 15]
  EXPECT_FALSE(bin.Admits(B(12, 0, 0, 22, 10, 10), 0));  // under the overhang
  EXPECT_TRUE(bin.Admits(B(15, 0, 0, 25, 10, 10), 0));   // touching its footprint only
}

TEST(BinStabilityTest, PickClassesTwoApartKeepTheirOrder) {
  const Instance in = Rules(StabilityLevel::kSupport);
  const StabilityContext context(in);
  const int class1 = 3, class2 = 4, class3 = 5, plain = 0;
  BinStability bin(&context);
  bin.Add(B(0, 0, 0, 10, 10, 10), class3);
  EXPECT_FALSE(bin.Admits(B(20, 0, 0, 30, 10, 10), class1));  // 3 >= 1 + 2, even beside it
  EXPECT_TRUE(bin.Admits(B(20, 0, 0, 30, 10, 10), class2));
  EXPECT_TRUE(bin.Admits(B(20, 0, 0, 30, 10, 10), plain));  // class 0 is exempt
  EXPECT_TRUE(bin.Admits(B(0, 0, 10, 10, 10, 20), class3));

  BinStability low(&context);
  low.Add(B(0, 0, 0, 10, 10, 10), class1);
  EXPECT_TRUE(low.Admits(B(0, 0, 10, 10, 10, 20), class3));  // later and higher: the right way
  BinStability unclassed(&context);
  unclassed.Add(B(0, 0, 0, 10, 10, 10), plain);
  EXPECT_TRUE(unclassed.Admits(B(0, 0, 10, 10, 10, 20), class1));
}

TEST(BinStabilityTest, NothingRestsOnAnUnstackableUnit) {
  const Instance in = Rules(StabilityLevel::kSupport);
  const StabilityContext context(in);
  BinStability bin(&context);
  bin.Add(B(0, 0, 0, 10, 10, 10), 2);
  bin.Add(B(10, 0, 0, 20, 10, 10), 0);
  EXPECT_FALSE(bin.Admits(B(0, 0, 10, 10, 10, 20), 2 - 2));
  EXPECT_FALSE(bin.Admits(B(5, 0, 10, 15, 10, 20), 0));  // half on it is still on it
  EXPECT_TRUE(bin.Admits(B(10, 0, 10, 20, 10, 20), 0));
  EXPECT_TRUE(bin.Admits(B(20, 0, 0, 30, 10, 10), 0));
}

TEST(BinStabilityTest, MaxLoadCountsEverythingTheLoadPathBrings) {
  const Instance in = Rules(StabilityLevel::kSupport);
  const StabilityContext context(in);
  BinStability bin(&context);
  bin.Add(B(0, 0, 0, 10, 10, 10), 1);                   // weak: max_load 5
  ASSERT_TRUE(bin.Admits(B(0, 0, 10, 10, 10, 20), 1));  // 4 kg on it
  bin.Add(B(0, 0, 10, 10, 10, 20), 1);
  EXPECT_TRUE(bin.Admits(B(0, 0, 20, 10, 10, 30), 0));   // 4 + 1 = 5: at the limit
  EXPECT_FALSE(bin.Admits(B(0, 0, 20, 10, 10, 30), 6));  // 4 + 2 = 6 > 5, two levels down
  // Half of a 2 kg box resting across the weak column and a floor box adds 1 kg.
  bin.Add(B(10, 0, 0, 20, 10, 10), 0);
  bin.Add(B(10, 0, 10, 20, 10, 20), 0);
  EXPECT_TRUE(bin.Admits(B(5, 0, 20, 15, 10, 30), 6));
  EXPECT_FALSE(bin.Admits(B(2, 0, 20, 12, 10, 30), 6));  // 1.6 kg on the weak side
}

TEST(BinStabilityTest, ComRejectsTheOverhangingStackOnlyWithItsLoad) {
  const Instance in = Rules(StabilityLevel::kCom);
  const StabilityContext context(in);
  BinStability bin(&context);
  bin.Add(B(0, 0, 0, 10, 10, 10), 0);
  EXPECT_FALSE(bin.Admits(B(6, 0, 10, 16, 10, 20), 0));  // centre beyond the edge
  ASSERT_TRUE(bin.Admits(B(4, 0, 10, 14, 10, 20), 0));   // centre 1 inside
  bin.Add(B(4, 0, 10, 14, 10, 20), 0);
  // The third box is itself inside its support's top, but tips the middle one (load path).
  EXPECT_FALSE(bin.Admits(B(8, 0, 20, 18, 10, 30), 0));
  EXPECT_TRUE(bin.Admits(B(2, 0, 20, 12, 10, 30), 0));
  // At kSupport the same candidate passes.
  const StabilityContext support = context.WithLevel(StabilityLevel::kSupport);
  BinStability loose(&support);
  loose.Add(B(0, 0, 0, 10, 10, 10), 0);
  loose.Add(B(4, 0, 10, 14, 10, 20), 0);
  EXPECT_TRUE(loose.Admits(B(8, 0, 20, 18, 10, 30), 0));
}

TEST(BinStabilityTest, ComAdmitsABridgeAndAsksForTheMargin) {
  const Instance in = Rules(StabilityLevel::kCom);
  const StabilityContext context(in);
  BinStability bin(&context);
  bin.Add(B(0, 0, 0, 10, 10, 10), 0);
  bin.Add(B(20, 0, 0, 30, 10, 10), 0);
  EXPECT_TRUE(bin.Admits(B(5, 0, 10, 25, 10, 20), 0));
  EXPECT_TRUE(bin.Admits(B(0, 0, 10, 20, 10, 20), 0));  // centre on the left pier's edge: margin 0
  EXPECT_FALSE(
      bin.Admits(B(2, 0, 10, 19, 10, 20), 0));  // centre 10.5 beyond it, short of the right

  const Instance wide = Rules(StabilityLevel::kCom, /*com_margin=*/2);
  const StabilityContext margin(wide);
  BinStability m(&margin);
  m.Add(B(0, 0, 0, 10, 10, 10), 0);
  EXPECT_FALSE(m.Admits(B(4, 0, 10, 14, 10, 20), 0));  // margin 1 < 2
  EXPECT_TRUE(m.Admits(B(3, 0, 10, 13, 10, 20), 0));   // margin 2
}

TEST(BinStabilityTest, EquilibriumGoesBeyondCom) {
  // Under a lateral 0.6 g a box on a 0.5-friction floor slides: com holds, equilibrium not.
  const Instance in = Rules(StabilityLevel::kEquilibrium, 0, 0.6);
  const StabilityContext context(in);
  EXPECT_FALSE(BinStability(&context).Admits(B(0, 0, 0, 10, 10, 10), 0));
  const StabilityContext com = context.WithLevel(StabilityLevel::kCom);
  EXPECT_TRUE(BinStability(&com).Admits(B(0, 0, 0, 10, 10, 10), 0));
  EXPECT_GT(context.stats().lp_solves, 0);

  const Instance calm = Rules(StabilityLevel::kEquilibrium);
  const StabilityContext still(calm);
  BinStability bin(&still);
  ASSERT_TRUE(bin.Admits(B(0, 0, 0, 10, 10, 10), 0));
  bin.Add(B(0, 0, 0, 10, 10, 10), 0);
  EXPECT_TRUE(bin.Admits(B(4, 0, 10, 14, 10, 20), 0));
  EXPECT_FALSE(bin.Admits(B(6, 0, 10, 16, 10, 20), 0));
}

// lateral_margin under a lateral load: a unit on another unit keeps its load margin x half its
// height inside the contact (StabilityOptions::lateral_margin); the floor is not inset, and
// without a lateral load the margin does nothing. A cube of side 10 on a cube at x offset s
// presses, under +0.2 g, at s + 5 + 0.2 x 5 = s + 6 on the contact [s, 10]; lateral_margin 0.4
// insets it by 2, to [s + 2, 8].
TEST(BinStabilityTest, LateralMarginInsetsContactsOnUnitsOnly) {
  auto with_margin = [](double lateral_g, double margin) {
    InstanceBuilder b;
    b.SetBin({{100, 100, 100}});
    b.AddItem({.sku = "cube", .size = {10, 10, 10}, .quantity = 10, .weight = 1});
    PackingOptions o;
    o.stability = {
        .level = StabilityLevel::kEquilibrium, .lateral_g = lateral_g, .lateral_margin = margin};
    b.SetOptions(o);
    return std::move(b).Build().value();
  };
  const Instance plain = with_margin(0.2, 0), reserved = with_margin(0.2, 0.4);
  const Instance calm = with_margin(0, 0.4);
  const StabilityContext plain_context(plain), reserved_context(reserved), calm_context(calm);
  BinStability a(&plain_context), b(&reserved_context), c(&calm_context);
  for (BinStability* m : {&a, &b, &c}) {
    ASSERT_TRUE(m->Admits(B(0, 0, 0, 10, 10, 10), 0));  // the floor: whole
    m->Add(B(0, 0, 0, 10, 10, 10), 0);
  }
  EXPECT_TRUE(a.Admits(B(3, 0, 10, 13, 10, 20), 0));   // 9 inside [3, 10]
  EXPECT_FALSE(b.Admits(B(3, 0, 10, 13, 10, 20), 0));  // 9 beyond [5, 8]
  EXPECT_TRUE(b.Admits(B(1, 0, 10, 11, 10, 20), 0));   // 7 inside [3, 8]
  EXPECT_TRUE(c.Admits(B(4, 0, 10, 14, 10, 20), 0));   // no lateral load: no inset
}

TEST(BinStabilityTest, CopiesAreIndependent) {
  const Instance in = Rules(StabilityLevel::kCom);
  const StabilityContext context(in);
  BinStability a(&context);
  a.Add(B(0, 0, 0, 10, 10, 10), 0);
  BinStability b = a;
  b.Add(B(0, 0, 10, 10, 10, 20), 0);
  const Box third = B(0, 0, 20, 10, 10, 30);
  EXPECT_FALSE(a.Admits(third, 0));  // touches nothing in `a`: no contact hull
  EXPECT_TRUE(b.Admits(third, 0));
}

// The incremental filter decides exactly as EvaluateLoadPath over the whole bin after each
// candidate: random boxes dropped onto a small grid of columns.
TEST(BinStabilityTest, IncrementalLoadPathAgreesWithTheWholeBin) {
  InstanceBuilder builder;
  builder.SetBin({{60, 60, 200}});
  std::mt19937_64 rng(7);
  for (int i = 0; i < 6; ++i) {
    const Length w = 8 + static_cast<Length>(rng() % 20), d = 8 + static_cast<Length>(rng() % 20);
    builder.AddItem({.sku = "i" + std::to_string(i),
                     .size = {w, d, 5},
                     .quantity = 40,
                     .weight = 1.0 + static_cast<double>(rng() % 5),
                     .max_load = i % 2 ? 12.0 : std::numeric_limits<double>::infinity()});
  }
  PackingOptions options;
  options.stability = {.level = StabilityLevel::kCom, .com_margin = 1};
  builder.SetOptions(options);
  const Instance in = std::move(builder).Build().value();
  const StabilityContext context(in);

  int admitted = 0, rejected = 0;
  for (int trial = 0; trial < 20; ++trial) {
    BinStability bin(&context);
    std::vector<Box> boxes;
    std::vector<double> masses;
    std::vector<int> items;
    for (int step = 0; step < 60; ++step) {
      const int item = static_cast<int>(rng() % in.items().size());
      const Dims& s = in.items()[item].size;
      const Length x = static_cast<Length>(rng() % (61 - s[0])),
                   y = static_cast<Length>(rng() % (61 - s[1]));
      Length z = 0;  // dropped: rests on the highest top under its footprint
      bool prism_clear = true;
      for (const Box& b : boxes) {
        if (FootprintOverlap(b, BoxAt({x, y, 0}, s)) > 0) z = std::max(z, b.hi.z);
      }
      const Box c = BoxAt({x, y, z}, s);
      for (const Box& b : boxes)
        prism_clear = prism_clear && !(FootprintOverlap(b, c) > 0 && b.lo.z >= c.hi.z);
      ASSERT_TRUE(prism_clear);
      std::vector<Box> with = boxes;
      std::vector<double> with_masses = masses;
      with.push_back(c);
      with_masses.push_back(context.mass(item));
      const std::vector<LoadPathUnit> path = EvaluateLoadPath(with, with_masses);
      bool expected = true;
      for (std::size_t k = 0; k < with.size(); ++k) {
        const int it = k + 1 < with.size() ? items[k] : item;
        expected =
            expected && path[k].margin >= 1 && path[k].load <= in.items()[it].max_load + 1e-9;
      }
      const bool got = bin.Admits(c, item);
      // A margin within rounding of the limit may go either way.
      bool borderline = false;
      for (const LoadPathUnit& u : path) {
        borderline = borderline || std::abs(u.margin - 1) < 1e-9 || std::abs(u.load - 12) < 1e-9;
      }
      if (!borderline) ASSERT_EQ(got, expected) << "trial " << trial << " step " << step;
      if (got) {
        bin.Add(c, item);
        boxes.push_back(c);
        masses.push_back(context.mass(item));
        items.push_back(item);
        ++admitted;
      } else {
        ++rejected;
      }
    }
  }
  EXPECT_GT(admitted, 100);
  EXPECT_GT(rejected, 100);
}

TEST(SetLoadPathFiguresTest, FillsLoadMarginAndCog) {
  const Instance in = Rules(StabilityLevel::kSupport);
  PackedBin bin;
  bin.placements = {{.item = 0, .position = {0, 0, 0}, .size = {10, 10, 10}},
                    {.item = 6, .position = {20, 0, 0}, .size = {10, 10, 10}},
                    {.item = 0, .position = {5, 0, 10}, .size = {20, 10, 10}}};
  const std::vector<double> masses = {1, 4, 2, 1, 1, 1, 2};
  SetLoadPathFigures(in, masses, bin);
  EXPECT_DOUBLE_EQ(bin.placements[0].load, 0.5);
  EXPECT_DOUBLE_EQ(bin.placements[1].load, 0.5);
  EXPECT_DOUBLE_EQ(bin.placements[2].load, 0.0);
  EXPECT_DOUBLE_EQ(bin.placements[2].com_margin, 5.0);
  // The bridge's 0.5 kg acts at x = 10 (its contact's point nearest x = 15): the left pier's
  // resultant is at (5 + 0.5 * 10) / 1.5, 10/3 from its edge.
  EXPECT_DOUBLE_EQ(bin.placements[0].com_margin, 10.0 / 3);
  EXPECT_DOUBLE_EQ(bin.cog[0], (5 + 2 * 25 + 15) / 4.0);
  EXPECT_DOUBLE_EQ(bin.cog[2], (5 + 2 * 5 + 15) / 4.0);
}

// A pallet 100 x 100 with overhang 50 per side: a 100-wide box overhanging the deck's edge x = 0
// by 40 keeps its centre on the deck, by 60 does not (com and equilibrium).
TEST(BinStabilityTest, PalletFloorIsTheDeck) {
  for (StabilityLevel level : {StabilityLevel::kCom, StabilityLevel::kEquilibrium}) {
    InstanceBuilder b;
    BinType pallet{{100, 100, 100}};
    pallet.overhang = {50, 50};
    b.SetBin(pallet);
    b.AddItem({.sku = "a", .size = {100, 100, 50}, .quantity = 2, .weight = 1});
    PackingOptions o;
    o.stability = {.level = level};
    b.SetOptions(o);
    const Instance in = std::move(b).Build().value();
    const StabilityContext context(in);
    BinStability bin(&context);
    EXPECT_FALSE(bin.Admits(B(-60, 0, 0, 40, 100, 50), 0));
    EXPECT_TRUE(bin.Admits(B(-40, 0, 0, 60, 100, 50), 0));
  }
}

}  // namespace
}  // namespace jp
