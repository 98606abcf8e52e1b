// Jampack's improvement search (core/planners/jampack/jampack_search.cpp): never more bins than
// EP-FFD at kBalanced, the orientation preference hook, quality budgets, and how often kFast
// uses more bins than EP-FFD (reported, since kFast makes no promise for large orders).
#include "core/planners/jampack/jampack_search.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "core/check/checker.h"
#include "core/optimize.h"
#include "core/stability/stability_model.h"
#include "tests/core/plan_compare.h"
#include "tests/core/random_orders.h"

namespace jp {
namespace {

using random_orders::MakeRandomOrder;

std::size_t Bins(const Instance& in, const Params& params) {
  Result<Solution> s = Optimize(in, params);
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  if (!s.ok()) return 0;
  EXPECT_TRUE(CheckPlan(in, *s).ok());
  return s->bins.size();
}

// At kBalanced EP-FFD's plan is a candidate before any search: a work budget of three candidate
// plans (the first pass, EP-FFD's, one decode) keeps this cheap without changing the promise.
TEST(JampackSearch, BalancedNeverUsesMoreBinsThanEpFfdAtAnySupportLevel) {
  int orders = 0, jampack_better = 0;
  std::map<double, int> by_support;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    random_orders::RandomOrder order = MakeRandomOrder(90'000 + seed, {.max_units = 80});
    ASSERT_TRUE(order.valid) << order.description;
    Params jampack{.planner = Planner::kJampack, .max_candidates = 3};
    jampack.jampack.quality = Quality::kBalanced;
    const std::size_t jp_bins = Bins(order.instance, jampack);
    const std::size_t ep_bins = Bins(order.instance, {.planner = Planner::kEpFfd});
    EXPECT_LE(jp_bins, ep_bins) << order.description;
    ++orders;
    jampack_better += jp_bins < ep_bins;
    ++by_support[order.instance.options().min_support];
  }
  EXPECT_GT(jampack_better, 0);
  EXPECT_EQ(by_support.size(), 4u);  // 0, 0.5, 0.75 and 1 all drawn
}

// Not a promise at kFast (a large order gets no search), so this counts and reports; on these
// small orders the search runs, EP-FFD's plan is a candidate and the count must be zero.
TEST(JampackSearch, FastReportsHowOftenItUsesMoreBinsThanEpFfd) {
  int worse = 0, orders = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    random_orders::RandomOrder order = MakeRandomOrder(70'000 + seed, {.max_units = 60});
    ASSERT_TRUE(order.valid) << order.description;
    Params fast{.planner = Planner::kJampack, .max_candidates = 3};
    const std::size_t jp_bins = Bins(order.instance, fast);
    const std::size_t ep_bins = Bins(order.instance, {.planner = Planner::kEpFfd});
    worse += jp_bins > ep_bins;
    ++orders;
  }
  std::printf("kFast: more bins than EP-FFD on %d of %d random orders\n", worse, orders);
  RecordProperty("fast_worse_than_ep_ffd", worse);
  EXPECT_EQ(worse, 0);
}

TEST(JampackSearch, ImprovesOnThePapersPassWithinTheBalancedBudget) {
  int improved = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    random_orders::RandomOrder order = MakeRandomOrder(50'000 + seed, {.max_units = 60});
    ASSERT_TRUE(order.valid);
    Params single{.planner = Planner::kJampack};
    single.jampack.search_orders = 0;
    Params searched{.planner = Planner::kJampack, .max_candidates = 200};
    searched.jampack.quality = Quality::kBalanced;
    const std::size_t a = Bins(order.instance, single), b = Bins(order.instance, searched);
    EXPECT_LE(b, a) << order.description;
    improved += b < a;
  }
  EXPECT_GT(improved, 0);
}

TEST(JampackSearch, TheSameSeedGivesTheSamePlanOnOneAndTwoThreads) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    random_orders::RandomOrder order = MakeRandomOrder(30'000 + seed, {.max_units = 80});
    Params one{.planner = Planner::kJampack, .max_candidates = 150};
    one.jampack.quality = Quality::kBest;
    one.jampack.seed = seed;
    Params two = one;
    two.threads = 2;
    Result<Solution> a = Optimize(order.instance, one), b = Optimize(order.instance, two);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(testing_plans::SamePlan(*a, *b)) << order.description;
  }
}

TEST(JampackSearch, PreferredOrientationIsTriedFirstAndZeroIsThePapersPass) {
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}});
  b.AddItem({"brick", {4, 2, 1}, 3, 0, Rotation::kAny});
  b.SetOptions({.min_support = 0.0});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  const StabilityContext stability(*in);
  const std::vector<Unit> order = {{0, 0}, {0, 1}, {0, 2}};
  const std::vector<Dims> allowed = AllowedOrientations(in->items()[0]);
  ASSERT_GE(allowed.size(), 3u);

  Result<std::vector<PackedBin>> paper = JampackPass(*in, order, stability, nullptr, nullptr);
  Result<std::vector<PackedBin>> zero = JampackPassPreferring(*in, order, {0}, stability, nullptr);
  ASSERT_TRUE(paper.ok() && zero.ok());
  ASSERT_EQ(zero->size(), paper->size());
  for (std::size_t k = 0; k < paper->front().placements.size(); ++k) {
    EXPECT_EQ(zero->front().placements[k].position, paper->front().placements[k].position);
    EXPECT_EQ(zero->front().placements[k].size, paper->front().placements[k].size);
  }
  EXPECT_EQ(paper->front().placements[0].size, allowed[0]);

  Result<std::vector<PackedBin>> turned =
      JampackPassPreferring(*in, order, {2}, stability, nullptr);
  ASSERT_TRUE(turned.ok());
  EXPECT_EQ(turned->front().placements[0].size, allowed[2]);
}

TEST(JampackSearch, QualityBudgetsGrowAndTheAutomaticDecodesFollowThem) {
  EXPECT_LT(BudgetOf(Quality::kFast).placements, BudgetOf(Quality::kBalanced).placements);
  EXPECT_LT(BudgetOf(Quality::kBalanced).placements, BudgetOf(Quality::kBest).placements);
  EXPECT_LT(BudgetOf(Quality::kFast).wall, BudgetOf(Quality::kBalanced).wall);
  EXPECT_EQ(AutoSearchOrders(100, Quality::kFast), BudgetOf(Quality::kFast).placements / 100);
  EXPECT_EQ(AutoSearchOrders(0, Quality::kBest), 0);
  // Less than two passes' worth: no search at all.
  EXPECT_EQ(AutoSearchOrders(BudgetOf(Quality::kFast).placements, Quality::kFast), 0);
}

}  // namespace
}  // namespace jp
