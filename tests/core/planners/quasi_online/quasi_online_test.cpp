// The quasi-online planner (Propose/Commit): the policy's first placement differs from the
// oracle's where an arrival order needs it; replaying Commit rebuilds the state; the window,
// the fallback, the thread count. Deterministic (decision budgets are
// either unlimited in effect or zero, never raced).
#include "core/planners/quasi_online/quasi_online.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/check/checker.h"
#include "core/planners/online.h"
#include "tests/core/random_orders.h"

namespace jp {
namespace {

constexpr std::chrono::milliseconds kAmple{60'000};

// As in policy_tree_test: A (1 x 1 x 2, may be laid down), B and C (2 x 1 x 1, fixed) in a
// 2 x 1 x 3 bin; the oracle stands A up, after which neither B nor C fits.
Instance ThreeItems() {
  InstanceBuilder b;
  b.SetBin(BinType{{2, 1, 3}});
  b.AddItem({"A", {1, 1, 2}, 1, 0, Rotation::kAny});
  b.AddItem({"B", {2, 1, 1}, 1, 0, Rotation::kNone});
  b.AddItem({"C", {2, 1, 1}, 1, 0, Rotation::kNone});
  b.SetOptions([] {
    PackingOptions o;
    o.sort_items = false;
    return o;
  }());
  return std::move(b).Build().value();
}

struct Arrivals {
  std::vector<OnlinePlacement> placements;  // one per arrival; bin -1 when none was given
  QuasiOnlineStats stats;
};

// Feeds `order` (item indices) to `planner` as a cell would: the next `lookahead` known, the
// rest as the catalogue still to come; a unit that fits the open bin nowhere opens no new bin.
Arrivals Feed(OnlinePlanner& planner, const Instance& in, const std::vector<int>& order,
              int lookahead) {
  Arrivals run;
  planner.OpenBin();
  for (std::size_t k = 0; k < order.size(); ++k) {
    std::vector<ItemType> known, to_come;
    for (std::size_t n = k + 1; n < order.size() && n <= k + lookahead; ++n) {
      known.push_back(in.items()[order[n]]);
    }
    for (std::size_t n = k + 1; n < order.size(); ++n) {
      to_come.push_back(in.items()[order[n]]);
      to_come.back().quantity = 1;
    }
    const ItemType& item = in.items()[order[k]];
    std::optional<OnlinePlacement> p = planner.Propose(item, known, to_come);
    if (!p) {
      run.placements.push_back({-1});
      continue;
    }
    planner.Commit(item, *p);
    run.placements.push_back(*p);
  }
  return run;
}

TEST(QuasiOnline, EveryArrivalOrderOfTheThreeItemCaseIsPackedAndAFirstNeedsADifferentPlace) {
  const Instance in = ThreeItems();
  const StabilityContext stability(in);
  Params params;
  params.quasi_online.lookahead = 0;
  params.quasi_online.decision_budget = kAmple;
  std::vector<int> order = {0, 1, 2};
  int orders = 0;
  do {
    ++orders;
    std::unique_ptr<QuasiOnlinePlanner> policy = MakeQuasiOnline(stability, params);
    const Arrivals run = Feed(*policy, in, order, 0);
    for (const OnlinePlacement& p : run.placements) EXPECT_EQ(p.bin, 0) << order[0];
    EXPECT_EQ(policy->Contents(0).boxes().size(), 3u);
    EXPECT_EQ(policy->Stats().decisions, 3);
    EXPECT_EQ(policy->Stats().fallbacks, 0);
    std::unique_ptr<OnlinePlanner> oracle = MakeHeightmapOnline(stability, params.heightmap);
    const Arrivals alone = Feed(*oracle, in, order, 0);
    if (order[0] == 0) {
      // The oracle stands A up and then fails; the policy lays it down.
      EXPECT_EQ(alone.placements[0].size, (Dims{1, 1, 2}));
      EXPECT_TRUE(std::any_of(alone.placements.begin(), alone.placements.end(),
                              [](const OnlinePlacement& p) { return p.bin < 0; }));
      EXPECT_EQ(run.placements[0].size[2], 1);
      EXPECT_GE(policy->Stats().oracle_calls, 1);
    }
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(orders, 6);
}

TEST(QuasiOnline, ThePlacementsDoNotDependOnTheThreadCount) {
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    const random_orders::RandomOrder order =
        random_orders::MakeRandomOrder(seed, {.max_units = 7, .max_item_types = 4});
    ASSERT_TRUE(order.valid);
    const Instance& in = order.instance;
    const StabilityContext stability(in);
    std::vector<int> arrivals;
    for (int i = 0; i < static_cast<int>(in.items().size()); ++i) {
      arrivals.insert(arrivals.end(), static_cast<std::size_t>(in.items()[i].quantity), i);
    }
    std::vector<std::vector<OnlinePlacement>> runs;
    for (int threads : {1, 2, 3}) {
      Params params;
      params.threads = threads;
      params.quasi_online.decision_budget = kAmple;
      std::unique_ptr<QuasiOnlinePlanner> policy = MakeQuasiOnline(stability, params);
      runs.push_back(Feed(*policy, in, arrivals, 1).placements);
    }
    for (std::size_t r = 1; r < runs.size(); ++r) {
      ASSERT_EQ(runs[r].size(), runs[0].size());
      for (std::size_t k = 0; k < runs[0].size(); ++k) {
        EXPECT_EQ(runs[r][k].bin, runs[0][k].bin) << order.description << " unit " << k;
        EXPECT_EQ(runs[r][k].at, runs[0][k].at) << order.description << " unit " << k;
        EXPECT_EQ(runs[r][k].size, runs[0][k].size) << order.description << " unit " << k;
      }
    }
  }
}

TEST(QuasiOnline, AZeroBudgetTakesTheOraclesPlacementAndCountsAFallback) {
  const Instance in = ThreeItems();
  const StabilityContext stability(in);
  Params params;
  params.quasi_online.decision_budget = std::chrono::milliseconds(0);
  std::unique_ptr<QuasiOnlinePlanner> policy = MakeQuasiOnline(stability, params);
  const Arrivals run = Feed(*policy, in, std::vector<int>{0, 1, 2}, 1);
  EXPECT_EQ(run.placements[0].size, (Dims{1, 1, 2}));  // the oracle's: A standing
  EXPECT_EQ(policy->Stats().decisions, 3);
  // Standing, A leaves B and C no place: those two decisions had nothing to fall back to.
  EXPECT_EQ(policy->Stats().fallbacks, 1);
  EXPECT_EQ(run.placements[1].bin, -1);
  EXPECT_EQ(run.placements[2].bin, -1);
}

// policy_tree_test's PartlyCovered case: A (1 x 1 x 2, may be laid down), S (1 x 1 x 1), W
// (2 x 1 x 1) in a 2 x 1 x 3 bin. No first placement of A packs both orders of S and W; the
// oracle's (standing, the first candidate) packs neither, laid down A packs "W then S".
TEST(QuasiOnline, WhenNoFirstPlacementPacksEveryOrderTheOneThatPacksTheMostIsTaken) {
  InstanceBuilder b;
  b.SetBin(BinType{{2, 1, 3}});
  b.AddItem({"A", {1, 1, 2}, 1, 0, Rotation::kAny});
  b.AddItem({"S", {1, 1, 1}, 1, 0, Rotation::kNone});
  b.AddItem({"W", {2, 1, 1}, 1, 0, Rotation::kNone});
  const Instance in = std::move(b).Build().value();
  const StabilityContext stability(in);
  Params params;
  params.quasi_online.lookahead = 0;
  params.quasi_online.decision_budget = kAmple;
  for (int threads : {1, 2}) {
    params.threads = threads;
    std::unique_ptr<QuasiOnlinePlanner> policy = MakeQuasiOnline(stability, params);
    const Arrivals run = Feed(*policy, in, {0, 2, 1}, 0);
    EXPECT_EQ(run.placements[0].size, (Dims{2, 1, 1})) << threads;  // laid down
    for (const OnlinePlacement& p : run.placements) EXPECT_EQ(p.bin, 0) << threads;
    EXPECT_EQ(policy->Stats().fallbacks, 0);
  }
  // The oracle alone stands A up and then places W nowhere.
  std::unique_ptr<OnlinePlanner> oracle = MakeHeightmapOnline(stability, params.heightmap);
  const Arrivals alone = Feed(*oracle, in, {0, 2, 1}, 0);
  EXPECT_EQ(alone.placements[0].size, (Dims{1, 1, 2}));
  EXPECT_EQ(alone.placements[1].bin, -1);
}

TEST(QuasiOnline, ReplayingCommitRebuildsTheSameState) {
  const random_orders::RandomOrder order = random_orders::MakeRandomOrder(7, {.max_units = 12});
  ASSERT_TRUE(order.valid);
  const Instance& in = order.instance;
  const StabilityContext stability(in);
  Params params;
  params.quasi_online.decision_budget = kAmple;
  std::unique_ptr<QuasiOnlinePlanner> live = MakeQuasiOnline(stability, params);
  std::vector<std::pair<int, OnlinePlacement>> committed;
  live->OpenBin();
  for (int i = 0; i < static_cast<int>(in.items().size()); ++i) {
    for (std::int64_t u = 0; u < in.items()[i].quantity; ++u) {
      std::optional<OnlinePlacement> p = live->Propose(in.items()[i], {}, {});
      if (!p) {
        live->OpenBin();
        p = live->Propose(in.items()[i], {}, {});
      }
      if (!p) continue;  // fits no empty bin
      live->Commit(in.items()[i], *p);
      committed.push_back({i, *p});
    }
  }
  ASSERT_FALSE(committed.empty());
  const std::int64_t decisions = live->Stats().decisions;
  std::unique_ptr<QuasiOnlinePlanner> replayed = MakeQuasiOnline(stability, params);
  int bins = 0;
  for (const auto& [item, p] : committed) {
    while (bins <= p.bin) bins = replayed->OpenBin() + 1;
    replayed->Commit(in.items()[item], p);
  }
  EXPECT_EQ(replayed->Stats().decisions, 0);  // Commit never searches
  EXPECT_EQ(live->Stats().decisions, decisions);
  EXPECT_EQ(replayed->OpenBins(), live->OpenBins());
  for (int b = 0; b < bins; ++b) {
    EXPECT_EQ(replayed->Contents(b).boxes(), live->Contents(b).boxes()) << b;
    EXPECT_EQ(replayed->Contents(b).weight(), live->Contents(b).weight()) << b;
  }
}

TEST(QuasiOnline, TheWindowClosesTheBinAfterItsUnitsAndOneBinIsOpenAtATime) {
  InstanceBuilder b;
  b.SetBin(BinType{{10, 10, 10}});
  b.AddItem({"cube", {2, 2, 2}, 5, 0, Rotation::kAny});
  const Instance in = std::move(b).Build().value();
  const StabilityContext stability(in);
  Params params;
  params.quasi_online.window_units = 2;
  params.quasi_online.decision_budget = kAmple;
  std::unique_ptr<QuasiOnlinePlanner> policy = MakeQuasiOnline(stability, params);
  const ItemType& cube = in.items()[0];
  EXPECT_FALSE(policy->Propose(cube, {}, {}));  // no bin open yet
  EXPECT_EQ(policy->OpenBin(), 0);
  for (int k = 0; k < 2; ++k) {
    auto p = policy->Propose(cube, {}, {});
    ASSERT_TRUE(p);
    policy->Commit(cube, *p);
  }
  EXPECT_FALSE(policy->Propose(cube, {}, {}));  // the window is full, though room is left
  EXPECT_EQ(policy->OpenBin(), 1);
  EXPECT_EQ(policy->OpenBins(), std::vector<int>{1});  // opening closed bin 0
  auto p = policy->Propose(cube, {}, {});
  ASSERT_TRUE(p);
  EXPECT_EQ(p->bin, 1);
}

}  // namespace
}  // namespace jp
