// The offline entry (Planner::kQuasiOnline through Optimize): units in the order's order, the
// decisions' figures in the plan, every plan valid at its level.
#include <gtest/gtest.h>

#include "core/check/checker.h"
#include "core/optimize.h"
#include "tests/core/random_orders.h"

namespace jp {
namespace {

constexpr std::chrono::milliseconds kAmple{60'000};

TEST(PackQuasiOnline, PacksTheThreeItemCaseInItsGivenOrderAndReportsTheDecisions) {
  // policy_tree_test's case: A first, which the oracle would stand up and so lose B and C.
  InstanceBuilder b;
  b.SetBin(BinType{{2, 1, 3}});
  b.AddItem({"A", {1, 1, 2}, 1, 0, Rotation::kAny});
  b.AddItem({"B", {2, 1, 1}, 1, 0, Rotation::kNone});
  b.AddItem({"C", {2, 1, 1}, 1, 0, Rotation::kNone});
  PackingOptions options;
  options.sort_items = false;
  b.SetOptions(options);
  const Instance in = std::move(b).Build().value();
  Params params{.planner = Planner::kQuasiOnline};
  params.quasi_online.decision_budget = kAmple;
  Result<Solution> s = Optimize(in, params);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->bins.size(), 1u);
  ASSERT_EQ(s->bins[0].placements.size(), 3u);
  EXPECT_EQ(s->bins[0].placements[0].item, 0);  // A arrived first
  EXPECT_EQ(s->bins[0].placements[0].size[2], 1);
  EXPECT_EQ(s->decision_stats.decisions, 3);
  EXPECT_EQ(s->decision_stats.fallbacks, 0);
  EXPECT_GE(s->decision_stats.planner_calls, 1);
  EXPECT_TRUE(CheckPlan(in, *s).ok());
  // The heightmap planner, same order, is the oracle alone: a second bin.
  Result<Solution> alone = Optimize(in, {.planner = Planner::kHeightmap});
  ASSERT_TRUE(alone.ok());
  EXPECT_EQ(alone->bins.size(), 2u);
  EXPECT_EQ(alone->decision_stats.decisions, 0);  // only the quasi-online planner reports them
}

// Through Optimize, so the plan is finished as every plan is before the checker sees it.
CheckReport PlanAndCheck(const Instance& in, const Params& params) {
  Result<Solution> s = Optimize(in, params);
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  if (!s.ok()) return {};
  return CheckPlan(in, *s);
}

TEST(PackQuasiOnline, RandomSmallOrdersPassTheCheckerAtTheirLevel) {
  Params params{.planner = Planner::kQuasiOnline};
  params.quasi_online.decision_budget = kAmple;
  for (int k = 0; k < 15; ++k) {
    const std::uint64_t seed = 300000 + k;
    const random_orders::RandomOrder order =
        random_orders::MakeRandomOrder(seed, {.max_units = 8, .max_item_types = 5});
    ASSERT_TRUE(order.valid) << order.description;
    const CheckReport report = PlanAndCheck(order.instance, params);
    EXPECT_TRUE(report.ok()) << order.description;
  }
  for (StabilityLevel level : {StabilityLevel::kSupport, StabilityLevel::kCom}) {
    for (int k = 0; k < 8; ++k) {
      const std::uint64_t seed = 310000 + k;
      const random_orders::RandomOrder order = random_orders::MakePalletOrder(
          seed, random_orders::RandomPalletSpec(seed, {.level = level}, 3, 8));
      ASSERT_TRUE(order.valid) << order.description;
      const CheckReport report = PlanAndCheck(order.instance, params);
      EXPECT_TRUE(report.ok()) << order.description;
    }
  }
}

}  // namespace
}  // namespace jp
