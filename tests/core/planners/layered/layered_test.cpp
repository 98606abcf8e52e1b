// The layered planner through Optimize: valid plans (CheckPlan at support and equilibrium) on
// random pallet orders and the VMAC challenges, the winning variant reported, the budget kept.
#include <gtest/gtest.h>

#include "core/check/checker.h"
#include "core/optimize.h"
#include "core/score/pallet_score.h"
#include "tests/core/plan_compare.h"
#include "tests/core/planners/layered/vmac_challenges.h"
#include "tests/core/random_orders.h"

namespace jp {
namespace {

// A few variant families keep the equilibrium tests quick; the full set runs in the bench.
Params LayeredParamsWith(std::uint32_t families, bool whole_order_jampack = false) {
  Params p;
  p.planner = Planner::kLayered;
  p.layered.variants = families;
  p.layered.whole_order_jampack = whole_order_jampack;
  return p;
}

void ExpectValid(const Instance& in, const Result<Solution>& plan, const std::string& what) {
  ASSERT_TRUE(plan.ok()) << what << ": " << plan.status().ToString();
  const CheckReport report = CheckPlan(in, *plan);
  EXPECT_TRUE(report.ok()) << what << ": " << report.violations.front();
  EXPECT_TRUE(plan->unpacked.empty()) << what;
  EXPECT_FALSE(plan->variant.empty()) << what;
}

TEST(Layered, PlansPassTheCheckerOnRandomPalletOrders) {
  for (StabilityLevel level :
       {StabilityLevel::kSupport, StabilityLevel::kCom, StabilityLevel::kEquilibrium}) {
    const int orders = level == StabilityLevel::kEquilibrium ? 4 : 15;
    for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(orders); ++seed) {
      random_orders::PalletOrderSpec spec;
      spec.min_units = 10;
      spec.max_units = level == StabilityLevel::kEquilibrium ? 40 : 120;
      spec.options.stability.level = level;
      random_orders::RandomOrder order = random_orders::MakePalletOrder(seed, spec);
      ASSERT_TRUE(order.valid);
      const std::uint32_t families = level == StabilityLevel::kSupport
                                         ? kLayeredRotateArticles | kLayeredJampackRest |
                                               kLayeredCentreRest | kLayeredCrossLayers |
                                               kLayeredSplitPallet
                                         : kLayeredRotateArticles | kLayeredJampackRest;
      ExpectValid(order.instance, Optimize(order.instance, LayeredParamsWith(families)),
                  order.description);
    }
  }
}

TEST(Layered, RulesBeyondSupportHoldInStrictMode) {
  // Pick classes, max_load, unstackable items: the filter's rules, sequence as placed.
  int strict = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    random_orders::PalletOrderSpec spec;
    spec.min_units = 10;
    spec.max_units = 60;
    spec.pick_class_chance = 0.3;
    spec.max_load_chance = 0.2;
    spec.unstackable_chance = 0.1;
    random_orders::RandomOrder order = random_orders::MakePalletOrder(seed, spec);
    ASSERT_TRUE(order.valid);
    if (!order.instance.strict_stability()) continue;  // no rule drawn for this order
    ++strict;
    const Result<Solution> plan =
        Optimize(order.instance, LayeredParamsWith(kLayeredRotateArticles | kLayeredJampackRest));
    ASSERT_TRUE(plan.ok()) << order.description;
    EXPECT_TRUE(CheckPlan(order.instance, *plan).ok()) << order.description;
  }
  EXPECT_GE(strict, 6);
}

TEST(Layered, Challenge2BeatsTheCompetitionPackList) {
  const Instance in = vmac_challenges::MakeInstance(vmac_challenges::Challenge2());
  const Result<Solution> plan = Optimize(in, LayeredParamsWith(kLayeredAllFamilies));
  ExpectValid(in, plan, "Challenge2");
  ASSERT_EQ(plan->bins.size(), 1u);
  // The competition's pack list scores 90.378330 (../shared/data/vmac/README.md).
  EXPECT_GE(ScorePallet(in, plan->bins[0], 0).score, 90.4);
}

TEST(Layered, ChallengesPassTheCheckerAtEquilibrium) {
  PackingOptions options;
  options.stability.level = StabilityLevel::kEquilibrium;
  for (const auto& c : {vmac_challenges::Challenge1(), vmac_challenges::Challenge2()}) {
    const Instance in = vmac_challenges::MakeInstance(c, options);
    const Result<Solution> plan =
        Optimize(in, LayeredParamsWith(kLayeredRotateArticles | kLayeredCrossLayers));
    ExpectValid(in, plan, c.name);
  }
}

TEST(Layered, ThePlanDoesNotDependOnTheThreads) {
  random_orders::PalletOrderSpec spec;
  spec.max_units = 80;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    random_orders::RandomOrder order = random_orders::MakePalletOrder(seed, spec);
    Params one = LayeredParamsWith(
        kLayeredUnspread | kLayeredCrossLayers | kLayeredSortWeight | kLayeredSplitPallet, true);
    Params two = one;
    two.threads = 2;
    const Result<Solution> a = Optimize(order.instance, one), b = Optimize(order.instance, two);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(testing_plans::SamePlan(*a, *b)) << order.description;
    EXPECT_EQ(a->variant, b->variant);
  }
}

TEST(Layered, TheWorkBudgetLimitsTheVariants) {
  const Instance in = vmac_challenges::MakeInstance(vmac_challenges::Challenge2());
  Params p = LayeredParamsWith(kLayeredAllFamilies, true);
  p.max_candidates = 1;
  const Result<Solution> first = Optimize(in, p);
  ExpectValid(in, first, "one candidate");
  // One candidate: the paper's plain layering, the first variant.
  EXPECT_EQ(first->variant, "area,turn0,whole,articles-as-given,layers,spread");
}

TEST(Layered, TheWholeOrderJampackVariantCanWin) {
  // One carton type that does not form a full layer and leaves the layers nothing to do
  // better: only the variant list decides; with whole-order Jampack on, the winner is one of
  // them and the plan is valid either way.
  const Instance in = vmac_challenges::MakeInstance(vmac_challenges::Challenge1());
  for (bool jampack : {false, true}) {
    const Result<Solution> plan = Optimize(in, LayeredParamsWith(0, jampack));
    ExpectValid(in, plan, jampack ? "with" : "without");
    if (!jampack) {
      EXPECT_NE(plan->variant, "jampack-whole-order");
    }
  }
}

TEST(Layered, ATimeBudgetReturnsTheBestPlanSoFar) {
  const Instance in = vmac_challenges::MakeInstance(vmac_challenges::Challenge1());
  Params p = LayeredParamsWith(kLayeredAllFamilies, true);
  p.time_budget = std::chrono::milliseconds(300);
  const auto start = std::chrono::steady_clock::now();
  const Result<Solution> plan = Optimize(in, p);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  ExpectValid(in, plan, "300 ms");
  // Generous slack for a loaded machine: a batch in flight finishes its variants.
  EXPECT_LT(elapsed, std::chrono::seconds(20));
}

TEST(Layered, OverhangPlansPassTheChecker) {
  // 433 x 433 cartons on 1200 x 800 with 50 of overhang: the use-overhang variants put 6 on the
  // floor instead of 2; the plan, whichever variant wins, passes the checker.
  BinType bin;
  bin.size = {1200, 800, 1000};
  bin.kind = BinKind::kPallet;
  bin.overhang = {50, 50};
  InstanceBuilder b;
  b.SetBin(bin);
  b.AddItem({"c", {433, 433, 200}, 24, 10, Rotation::kUpright});
  const Instance in = std::move(b).Build().value();
  const Result<Solution> plan = Optimize(in, LayeredParamsWith(kLayeredUseOverhang));
  ExpectValid(in, plan, "overhang");
  // On the deck alone 2 per layer, 10 per pallet: one pallet only with the overhang.
  EXPECT_EQ(plan->bins.size(), 1u);
}

}  // namespace
}  // namespace jp
