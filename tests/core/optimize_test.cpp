// Optimize's shared parameters: time budget (elapsed asserted), work budget, threads,
// new_solution.
#include "core/optimize.h"

#include <gtest/gtest.h>

#include <chrono>

#include "core/check/checker.h"
#include "plan_compare.h"
#include "random_orders.h"

namespace jp {
namespace {

using Clock = std::chrono::steady_clock;

// 400 cubes of edge 6 in a 10^3 bin: one per bin, while the volume bound says 87, so Jampack's
// order search never reaches the bound and runs until its work or time budget ends.
Instance OnePerBin() {
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}});
  b.AddItem({"cube", {6, 6, 6}, 400, 0, Rotation::kAny});
  b.SetOptions({.min_support = 0.0});
  return std::move(b).Build().value();
}

Instance Random(std::uint64_t seed, std::int64_t units) {
  random_orders::RandomOrder order = random_orders::MakeRandomOrder(seed, {.max_units = units});
  EXPECT_TRUE(order.valid) << order.description;
  return std::move(order.instance);
}

// Slack for a loaded 2-core machine: generous, since only "returns soon after" is the claim.
constexpr auto kSlack = std::chrono::milliseconds(1500);

TEST(TimeBudget, TheBestPlanSoFarComesBackWhenItRunsOut) {
  const Instance in = OnePerBin();
  for (Planner planner : {Planner::kJampack, Planner::kAuto}) {
    Params params{.planner = planner, .time_budget = std::chrono::milliseconds(200)};
    params.jampack.search_orders = 1'000'000'000;  // time, not work, ends this search
    const Clock::time_point start = Clock::now();
    Result<Solution> s = Optimize(in, params);
    const auto elapsed = Clock::now() - start;
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    EXPECT_LT(elapsed, params.time_budget + kSlack);
    EXPECT_GE(elapsed, params.time_budget);  // it did search until the budget ran out
    EXPECT_TRUE(CheckPlan(in, *s).ok());
    EXPECT_EQ(s->bins.size(), 400u);
  }
}

TEST(TimeBudget, RandomOrdersUnderABudgetGiveValidPlansInTime) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Instance in = Random(seed, 400);
    Params params{.planner = Planner::kAuto, .time_budget = std::chrono::milliseconds(200)};
    params.jampack.search_orders = 1'000'000'000;
    const Clock::time_point start = Clock::now();
    Result<Solution> s = Optimize(in, params);
    EXPECT_LT(Clock::now() - start, params.time_budget + kSlack) << seed;
    // Out of time before a first complete plan is the one other proper answer.
    if (!s.ok()) {
      EXPECT_EQ(s.status().code(), StatusCode::kDeadlineExceeded) << s.status().ToString();
      continue;
    }
    EXPECT_TRUE(CheckPlan(in, *s).ok()) << seed;
  }
}

TEST(WorkBudget, MaxCandidatesBoundsTheSearchDeterministically) {
  const Instance in = OnePerBin();
  int reported = 0;
  Params params{.max_candidates = 5, .new_solution = [&](const Solution&) { ++reported; }};
  params.jampack.search_orders = 1'000'000'000;
  const Clock::time_point start = Clock::now();
  Result<Solution> a = Optimize(in, params);
  ASSERT_TRUE(a.ok());
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(30));  // 5 passes, not a billion
  Result<Solution> b = Optimize(in, params);
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(testing_plans::SamePlan(*a, *b));
}

// Plans and every report on the way must not depend on the thread count. Orders where the search
// improves on its first plan many times make a wrong speculation show.
TEST(Threads, GiveTheSamePlanAsOneThreadForAFixedWorkBudget) {
  int searches_that_improved = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Instance in = Random(seed, 150);
    for (Planner planner : {Planner::kJampack, Planner::kAuto}) {
      std::vector<Solution> serial_reports, parallel_reports;
      Params one{.planner = planner,
                 .new_solution = [&](const Solution& s) { serial_reports.push_back(s); }};
      one.jampack.search_orders = 300;
      one.jampack.seed = seed;
      Result<Solution> serial = Optimize(in, one);
      ASSERT_TRUE(serial.ok());
      searches_that_improved += serial_reports.size() > 2;
      for (int threads : {2, 4}) {
        Params many = one;
        many.threads = threads;
        many.new_solution = [&](const Solution& s) { parallel_reports.push_back(s); };
        parallel_reports.clear();
        Result<Solution> parallel = Optimize(in, many);
        ASSERT_TRUE(parallel.ok());
        EXPECT_TRUE(testing_plans::SamePlan(*serial, *parallel))
            << "seed " << seed << ", threads " << threads;
        ASSERT_EQ(serial_reports.size(), parallel_reports.size()) << seed;
        for (std::size_t k = 0; k < serial_reports.size(); ++k) {
          EXPECT_TRUE(testing_plans::SamePlan(serial_reports[k], parallel_reports[k])) << seed;
        }
      }
    }
  }
  EXPECT_GT(searches_that_improved, 0);
}

TEST(NewSolution, ReceivesStrictlyImprovingPlansEndingWithTheResultsBinCount) {
  int cases_with_improvements = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const Instance in = Random(seed, 100);
    std::vector<Solution> seen;
    Params params{.planner = Planner::kAuto,
                  .new_solution = [&](const Solution& s) { seen.push_back(s); }};
    params.jampack.search_orders = 200;
    Result<Solution> result = Optimize(in, params);
    ASSERT_TRUE(result.ok());
    ASSERT_FALSE(seen.empty()) << seed;
    for (std::size_t k = 0; k < seen.size(); ++k) {
      EXPECT_TRUE(CheckPlan(in, seen[k]).ok()) << seed << " report " << k;
      if (k > 0) {
        EXPECT_TRUE(ObjectiveOf(seen[k].bins).BetterThan(ObjectiveOf(seen[k - 1].bins)))
            << seed << " report " << k;
      }
    }
    EXPECT_EQ(seen.back().bins.size(), result->bins.size()) << seed;
    cases_with_improvements += seen.size() > 1;
  }
  EXPECT_GT(cases_with_improvements, 0);  // else the test shows nothing
}

TEST(PlanObjective, FewestBinsThenFullerBinsButTheLast) {
  auto bin_of = [](Length edge) {
    PackedBin b;
    b.placements.push_back({0, 0, {0, 0, 0}, {edge, edge, edge}, 0, 1.0});
    return b;
  };
  const PlanObjective two_full_first = ObjectiveOf({bin_of(4), bin_of(1)});
  const PlanObjective two_full_last = ObjectiveOf({bin_of(1), bin_of(4)});
  const PlanObjective three = ObjectiveOf({bin_of(4), bin_of(4), bin_of(4)});
  EXPECT_TRUE(two_full_first.BetterThan(two_full_last));
  EXPECT_FALSE(two_full_last.BetterThan(two_full_first));
  EXPECT_TRUE(two_full_last.BetterThan(three));
  EXPECT_FALSE(two_full_first.BetterThan(two_full_first));
}

}  // namespace
}  // namespace jp
