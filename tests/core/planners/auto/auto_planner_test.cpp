// Planner::kAuto keeps the best of the planners it runs, by PlanObjective.
#include <gtest/gtest.h>

#include "../../plan_compare.h"
#include "../../random_orders.h"
#include "core/check/checker.h"
#include "core/optimize.h"
#include "core/score/pallet_score.h"
#include "tests/core/planners/layered/vmac_challenges.h"

namespace jp {
namespace {

TEST(Auto, PicksTheBetterPlanWhicheverPlannerFoundIt) {
  int ep_ffd_wins = 0, jampack_wins = 0;
  for (std::uint64_t seed = 1; seed <= 80; ++seed) {
    random_orders::RandomOrder order = random_orders::MakeRandomOrder(seed, {.max_units = 60});
    ASSERT_TRUE(order.valid);
    const Instance& in = order.instance;
    // Jampack's single pass (no order search), so EP-FFD can win.
    Params params;
    params.jampack.search_orders = 0;
    params.planner = Planner::kJampack;
    Result<Solution> jampack = Optimize(in, params);
    params.planner = Planner::kEpFfd;
    Result<Solution> ep_ffd = Optimize(in, params);
    params.planner = Planner::kAuto;
    Result<Solution> best = Optimize(in, params);
    ASSERT_TRUE(jampack.ok() && ep_ffd.ok() && best.ok()) << order.description;
    EXPECT_TRUE(CheckPlan(in, *best).ok()) << order.description;
    const bool ep_better = ObjectiveOf(ep_ffd->bins).BetterThan(ObjectiveOf(jampack->bins));
    const Solution& expected = ep_better ? *ep_ffd : *jampack;  // ties: the earlier, Jampack
    EXPECT_TRUE(testing_plans::SamePlan(*best, expected)) << order.description;
    if (ep_ffd->bins.size() < jampack->bins.size()) ++ep_ffd_wins;
    if (jampack->bins.size() < ep_ffd->bins.size()) ++jampack_wins;
  }
  // Both directions occur, so both branches of the choice were exercised.
  EXPECT_GT(ep_ffd_wins, 0);
  EXPECT_GT(jampack_wins, 0);
}

// The worker cancels through the progress callback: it must keep being asked during every
// planner auto runs, not only the first.
TEST(Auto, AsksTheProgressCallbackDuringEveryPlanner) {
  InstanceBuilder b;
  b.SetBin({{100, 100, 100}});
  b.AddItem({"a", {10, 10, 10}, 3000, 0, Rotation::kAny});
  const Instance in = std::move(b).Build().value();
  int passes_started = 0;
  std::int64_t last = -1;
  Params params{.planner = Planner::kAuto, .progress = [&](std::int64_t placed, std::int64_t) {
                  if (placed < last || last < 0) ++passes_started;
                  last = placed;
                  return true;
                }};
  ASSERT_TRUE(Optimize(in, params).ok());
  EXPECT_EQ(passes_started, 2);  // Jampack's pass, then EP-FFD's
  // Cancelling in the second planner's pass stops auto.
  passes_started = 0;
  last = -1;
  params.progress = [&](std::int64_t placed, std::int64_t) {
    if (placed < last || last < 0) ++passes_started;
    last = placed;
    return passes_started < 2 || placed < 100;
  };
  EXPECT_EQ(Optimize(in, params).status().code(), StatusCode::kCancelled);
}

TEST(Auto, IncludesLayeredForPalletsOnlyAndRanksPalletsByScore) {
  const Instance pallet = vmac_challenges::MakeInstance(vmac_challenges::Challenge2());
  Params p;
  p.planner = Planner::kAuto;
  p.layered.variants = kLayeredUnspread | kLayeredCrossLayers | kLayeredJampackRest;
  const Result<Solution> best = Optimize(pallet, p);
  ASSERT_TRUE(best.ok()) << best.status().ToString();
  EXPECT_TRUE(CheckPlan(pallet, *best).ok());
  EXPECT_FALSE(best->variant.empty());
  // Layered wins Challenge2 on score (one pallet each): auto reports its variant.
  p.planner = Planner::kJampack;
  const Result<Solution> jampack = Optimize(pallet, p);
  ASSERT_TRUE(jampack.ok());
  ASSERT_EQ(best->bins.size(), 1u);
  EXPECT_GT(ScorePallet(pallet, best->bins[0], 0).score,
            ScorePallet(pallet, jampack->bins[0], 0).score);
  // A bin that is not a pallet: auto as before (no variant).
  random_orders::RandomOrder box = random_orders::MakeRandomOrder(3, {.max_units = 40});
  ASSERT_FALSE(box.instance.bin().is_pallet());
  const Result<Solution> plain = Optimize(box.instance, {.planner = Planner::kAuto});
  ASSERT_TRUE(plain.ok());
  EXPECT_TRUE(plain->variant.empty());
}

}  // namespace
}  // namespace jp
