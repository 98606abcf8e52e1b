#include "core/planners/registry.h"

#include <gtest/gtest.h>

#include <set>

#include "core/check/checker.h"
#include "tests/core/planners/table_ii_test_util.h"

namespace jp {
namespace {

TEST(Registry, EveryPlannerHasOneRowAndAUniqueName) {
  std::set<std::string_view> names;
  for (Planner p : {Planner::kJampack, Planner::kEpFfd, Planner::kLayered, Planner::kHeightmap,
                    Planner::kQuasiOnline, Planner::kAuto}) {
    const PlannerEntry& e = EntryOf(p);
    EXPECT_EQ(e.planner, p);
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
    ASSERT_NE(FindPlanner(e.name), nullptr) << e.name;
    EXPECT_EQ(FindPlanner(e.name)->planner, p);
    EXPECT_NE(e.plan, nullptr);
  }
  EXPECT_EQ(PlannerRegistry().size(), names.size());
  EXPECT_EQ(PlannerNames(), "jampack, ep-ffd, layered, heightmap, quasi-online, auto");
  EXPECT_EQ(FindPlanner("Jampack"), nullptr);
  EXPECT_EQ(FindPlanner(""), nullptr);
}

TEST(Registry, AutoRunsTheOfflineMultiBinPlanners) {
  EXPECT_TRUE(EntryOf(Planner::kJampack).joins_auto);
  EXPECT_TRUE(EntryOf(Planner::kEpFfd).joins_auto);
  EXPECT_FALSE(EntryOf(Planner::kAuto).joins_auto);
  EXPECT_EQ(EntryOf(Planner::kJampack).params, "jampack");
  EXPECT_EQ(EntryOf(Planner::kEpFfd).params, "ep_ffd");
  // Heightmap minimization packs fewer units a bin than Jampack (docs/benchmarks.md, issue 10).
  EXPECT_FALSE(EntryOf(Planner::kHeightmap).joins_auto);
  EXPECT_EQ(EntryOf(Planner::kHeightmap).params, "heightmap");
  EXPECT_NE(EntryOf(Planner::kHeightmap).online, nullptr);
  // The quasi-online policy takes units in the order's order: it cannot join `auto`.
  EXPECT_FALSE(EntryOf(Planner::kQuasiOnline).joins_auto);
  EXPECT_EQ(EntryOf(Planner::kQuasiOnline).params, "quasi_online");
}

TEST(Registry, EveryPlannerRunsThroughOptimizeToAValidPlan) {
  const Instance in = TableIIInstance();
  for (const PlannerEntry& e : PlannerRegistry()) {
    Result<Solution> s = Optimize(in, {.planner = e.planner});
    ASSERT_TRUE(s.ok()) << e.name << ": " << s.status().ToString();
    EXPECT_TRUE(CheckPlan(in, *s).ok()) << e.name;
    // Table II: Jampack one bin (heightmap too), EP-FFD two, auto the better of the two.
    EXPECT_EQ(s->bins.size(), e.planner == Planner::kEpFfd ? 2u : 1u) << e.name;
  }
}

TEST(Registry, OnlineFormsWhereThePlannerHasOne) {
  for (const PlannerEntry& e : PlannerRegistry()) {
    if (!e.online) continue;
    std::unique_ptr<OnlinePlanner> online = e.online(BinType{{10, 10, 10}}, PackingOptions{});
    ASSERT_NE(online, nullptr) << e.name;
    EXPECT_EQ(online->OpenBin(), 0);
  }
  EXPECT_NE(EntryOf(Planner::kJampack).online, nullptr);
  EXPECT_EQ(EntryOf(Planner::kAuto).online, nullptr);
}

}  // namespace
}  // namespace jp
