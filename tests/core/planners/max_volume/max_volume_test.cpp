// Objective::kMaxVolume through Optimize: one bin, the rest unpacked with a reason, the BRKGA
// search finding what the planner's own sort misses.
#include "core/planners/max_volume/max_volume.h"

#include <random>

#include <gtest/gtest.h>

#include "core/check/checker.h"
#include "core/optimize.h"
#include "tests/core/plan_compare.h"

namespace jp {
namespace {

// A 10^3 bin: a 6^3 cube (sorted first by base area, it blocks every column) and four 5x5x10
// columns that fill the bin exactly. The best fill is 100 %: the four columns, the cube left.
Instance CubeOrColumns(bool keep_order = false) {
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}});
  b.AddItem({"cube", {6, 6, 6}, 1, 0, Rotation::kAny});
  b.AddItem({"column", {5, 5, 10}, 4, 0, Rotation::kAny});
  b.SetOptions({.min_support = 0.75, .sort_items = !keep_order});
  return std::move(b).Build().value();
}

Params MaxVolume(Planner planner) {
  Params p;
  p.planner = planner;
  p.objective = Objective::kMaxVolume;
  return p;
}

Volume Loaded(const Solution& s) {
  Volume v = 0;
  for (const PackedBin& b : s.bins) v += PackedVolume(b);
  return v;
}

TEST(MaxVolume, FindsTheKnownBestFillAndReportsWhatIsLeft) {
  const Instance in = CubeOrColumns();
  for (Planner planner : {Planner::kJampack, Planner::kEpFfd}) {
    Result<Solution> s = Optimize(in, MaxVolume(planner));
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    ASSERT_EQ(s->bins.size(), 1u);
    EXPECT_EQ(Loaded(*s), Volume{1000});
    ASSERT_EQ(s->unpacked.size(), 1u);
    EXPECT_EQ(s->unpacked[0].item, 0);
    EXPECT_EQ(s->unpacked[0].quantity, 1);
    EXPECT_EQ(s->unpacked[0].reason, kLeftOutOfOneBin);
    CheckReport report = CheckPlan(in, *s);
    EXPECT_TRUE(report.ok()) << (report.violations.empty() ? "" : report.violations[0]);
  }
}

// The default objective keeps every unit: the same order takes two bins.
TEST(MaxVolume, TheDefaultObjectiveStillPacksEverything) {
  Params p;
  Result<Solution> s = Optimize(CubeOrColumns(), p);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->bins.size(), 2u);
  EXPECT_TRUE(s->unpacked.empty());
}

// The planner's first pass alone (max_candidates 1, or keep_order) loads the cube only.
TEST(MaxVolume, TheFirstPassIsThePlannersOwnOrder) {
  Params p = MaxVolume(Planner::kJampack);
  p.max_candidates = 1;
  Result<Solution> one = Optimize(CubeOrColumns(), p);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(Loaded(*one), Volume{216});
  Result<Solution> kept = Optimize(CubeOrColumns(true), MaxVolume(Planner::kJampack));
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(Loaded(*kept), Volume{216});
  EXPECT_EQ(kept->unpacked.size(), 1u);
  EXPECT_EQ(kept->unpacked[0].quantity, 4);
}

TEST(MaxVolume, OtherPlannersRefuseIt) {
  for (Planner planner :
       {Planner::kLayered, Planner::kHeightmap, Planner::kQuasiOnline, Planner::kAuto}) {
    Result<Solution> s = Optimize(CubeOrColumns(), MaxVolume(planner));
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.status().message().find("max_volume"), std::string::npos);
  }
}

// More cargo than one bin holds, box types in the style of Bischoff & Ratcliff.
Instance Cargo(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  InstanceBuilder b;
  b.SetBin({{60, 25, 22}});
  for (int t = 0; t < 6; ++t) {
    const Dims size{static_cast<Length>(3 + rng() % 10), static_cast<Length>(3 + rng() % 10),
                    static_cast<Length>(3 + rng() % 10)};
    b.AddItem({"t" + std::to_string(t), size, static_cast<std::int64_t>(20 + rng() % 20), 1.0});
  }
  b.SetOptions({.min_support = 0.0});
  return std::move(b).Build().value();
}

TEST(MaxVolume, SearchNeverLosesToTheFirstPassAndIsTheSameOnAnyThreadCount) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Instance in = Cargo(seed);
    Params first = MaxVolume(Planner::kJampack);
    first.max_candidates = 1;
    Params search = MaxVolume(Planner::kJampack);
    search.max_candidates = 120;
    Result<Solution> a = Optimize(in, first), one = Optimize(in, search);
    search.threads = 2;
    Result<Solution> two = Optimize(in, search);
    ASSERT_TRUE(a.ok() && one.ok() && two.ok());
    EXPECT_GE(Loaded(*one), Loaded(*a)) << seed;
    EXPECT_TRUE(testing_plans::SamePlan(*one, *two)) << seed;
    CheckReport report = CheckPlan(in, *one);
    EXPECT_TRUE(report.ok()) << (report.violations.empty() ? "" : report.violations[0]);
  }
}

// new_solution sees strictly better loads, the last one the result's.
TEST(MaxVolume, NewSolutionReportsImprovingLoads) {
  const Instance in = Cargo(4);
  Params p = MaxVolume(Planner::kJampack);
  p.max_candidates = 120;
  std::vector<Volume> seen;
  p.new_solution = [&](const Solution& s) { seen.push_back(Loaded(s)); };
  Result<Solution> s = Optimize(in, p);
  ASSERT_TRUE(s.ok());
  ASSERT_FALSE(seen.empty());
  for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_GT(seen[k], seen[k - 1]);
  EXPECT_EQ(seen.back(), Loaded(*s));
}

}  // namespace
}  // namespace jp
