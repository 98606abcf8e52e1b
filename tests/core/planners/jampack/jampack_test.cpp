// Jampack (core/planners/jampack/jampack.cpp and its search, jampack_search.cpp, also exercised
// by tests/core/optimize_test.cpp): the paper's worked example (Agarwal et al., Table II and
// Fig. 4), rotation, support and weight rules.
#include <gtest/gtest.h>

#include "core/optimize.h"
#include "tests/core/planners/table_ii_test_util.h"

namespace jp {
namespace {

TEST(JampackTableII, PacksAllThreeInOneBinAtTheTablesPositions) {
  Result<Solution> s = Optimize(TableIIInstance(), {.planner = Planner::kJampack});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->bins.size(), 1u);
  EXPECT_EQ(PositionOf(s->bins[0], 0), (Point{0, 0, 0}));
  EXPECT_EQ(PositionOf(s->bins[0], 1), (Point{0, 4, 0}));
  EXPECT_EQ(PositionOf(s->bins[0], 2), (Point{4, 0, 4}));
  EXPECT_TRUE(s->unpacked.empty());
}

TEST(JampackRotation, UsesARotationWhenTheGivenOneDoesNotFit) {
  InstanceBuilder b;
  b.SetBin({{10, 4, 4}});
  b.AddItem({"long", {4, 10, 4}, 1, 0, Rotation::kAny});
  b.AddItem({"stiff", {4, 10, 4}, 1, 0, Rotation::kNone});
  b.SetOptions({.min_support = 0.0});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  Result<Solution> s = Optimize(*in, {});
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->bins.size(), 1u);
  EXPECT_EQ(s->bins[0].placements[0].size, (Dims{10, 4, 4}));
  ASSERT_EQ(s->unpacked.size(), 1u);
  EXPECT_EQ(s->unpacked[0].item, 1);
}

TEST(JampackSupport, RefusesOverhangBelowMinSupport) {
  // A 6x10 base item on a 4-wide block: only 40 % supported; with min_support 0.75 it must go
  // on the floor beside it instead.
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}});
  b.AddItem({"block", {4, 10, 5}, 1, 0, Rotation::kNone});
  b.AddItem({"plate", {6, 10, 2}, 1, 0, Rotation::kNone});
  b.SetOptions({.min_support = 0.75, .sort_items = false});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  Result<Solution> s = Optimize(*in, {});
  ASSERT_TRUE(s.ok());
  for (const Placement& p : s->bins[0].placements) EXPECT_GE(p.support, 0.75);
}

// Under a lateral load Jampack tries the candidates lowest top first (JampackPolicy::LowestFit):
// a post 1 x 1 x 3 that may lie down is laid down (top 1) although it stands alone at 0.2 g
// (3 < 5 x 1) and its given rotation comes first; without a lateral load it stands as given.
TEST(JampackLateral, LaysAUnitDownWhenItsTopIsLower) {
  for (double lateral_g : {0.0, 0.2}) {
    InstanceBuilder b;
    b.SetBin({{10, 10, 10}});
    b.AddItem({"post", {1, 1, 3}, 1, 1.0, Rotation::kAny});
    PackingOptions options;
    options.stability.level = StabilityLevel::kEquilibrium;
    options.stability.lateral_g = lateral_g;
    b.SetOptions(options);
    Result<Instance> in = std::move(b).Build();
    ASSERT_TRUE(in.ok());
    Result<Solution> s = Optimize(*in, {.planner = Planner::kJampack});
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    ASSERT_EQ(s->bins.size(), 1u);
    EXPECT_EQ(s->bins[0].placements[0].size[2], lateral_g > 0 ? 1 : 3) << lateral_g;
  }
}

TEST(JampackWeight, OpensANewBinAtMaxWeight) {
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}, 10.0});
  b.AddItem({"heavy", {2, 2, 2}, 3, 4.0, Rotation::kAny});
  b.SetOptions({.min_support = 0.0});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  Result<Solution> s = Optimize(*in, {});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->bins.size(), 2u);
}

}  // namespace
}  // namespace jp
