// Jampack (core/planners/jampack/jampack.cpp and its search, jampack_search.cpp, also exercised
// by tests/core/optimize_test.cpp): the paper's worked example (Agarwal et al., Table II and
// Fig. 4), rotation, support and weight rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <span>
#include <vector>

#include "core/check/checker.h"

#include "core/optimize.h"
#include "core/planners/registry.h"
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

// Planning buffer (options.buffer, docs/planners.md "Planning buffer"), the worked example: bin
// 44 x 22 x 20, two units a 20 x 20 x 10 then c 40 x 20 x 5, fixed orientation, in order. With
// buffer 0.1 a owns 22 x 22 (margin 2, offset 1): the two a sit at x 1 and 23, 2 apart, and fill
// the floor's reservations. c (margin 4 x 2, offset 2 x 1) bridges them at (2, 1, 10): only
// 2 x 19 x 20 of its 40 x 20 base is over real tops (0.95), although the reservations under it
// cover all of it. min_support 0.96 sends it to a second bin, 0.9 accepts it.
Instance BufferExample(double buffer, double min_support, bool with_bridge) {
  InstanceBuilder b;
  b.SetBin({{44, 22, 20}});
  b.AddItem({"a", {20, 20, 10}, 2, 0, Rotation::kNone});
  if (with_bridge) b.AddItem({"c", {40, 20, 5}, 1, 0, Rotation::kNone});
  b.SetOptions({.min_support = min_support, .sort_items = false, .buffer = buffer});
  Result<Instance> in = std::move(b).Build();
  EXPECT_TRUE(in.ok()) << in.status().ToString();
  return std::move(in).value();
}

const Placement* FindUnit(const Solution& s, int item, std::size_t* bin = nullptr) {
  for (std::size_t b = 0; b < s.bins.size(); ++b) {
    for (const Placement& p : s.bins[b].placements) {
      if (p.item != item) continue;
      if (bin) *bin = b;
      return &p;
    }
  }
  return nullptr;
}

TEST(JampackBuffer, SideBySideUnitsEndUpTheBufferApart) {
  for (Planner planner : {Planner::kJampack, Planner::kEpFfd, Planner::kAuto}) {
    const Instance in = BufferExample(0.1, 0, false);
    Result<Solution> s = Optimize(in, {.planner = planner});
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    ASSERT_EQ(s->bins.size(), 1u);
    std::vector<Point> at;
    for (const Placement& p : s->bins[0].placements) {
      at.push_back(p.position);
      EXPECT_EQ(p.size, (Dims{20, 20, 10}));  // placements are the real boxes
    }
    std::sort(at.begin(), at.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
    EXPECT_EQ(at, (std::vector<Point>{{1, 1, 0}, {23, 1, 0}}));
    EXPECT_EQ(at[1].x - (at[0].x + 20), BufferMargin(0.1, 20));
    EXPECT_TRUE(CheckPlan(in, *s).ok()) << CheckPlan(in, *s).violations[0];
  }
}

TEST(JampackBuffer, ABridgeIsJudgedOnTheRealTopsUnderIt) {
  {
    const Instance in = BufferExample(0.1, 0.96, true);
    Result<Solution> s = Optimize(in, {.planner = Planner::kJampack});
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    ASSERT_EQ(s->bins.size(), 2u);  // 0.95 real support < 0.96: not on the two a
    std::size_t bin = 0;
    const Placement* c = FindUnit(*s, 1, &bin);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(bin, 1u);
    EXPECT_EQ(c->position, (Point{2, 1, 0}));
    EXPECT_TRUE(CheckPlan(in, *s).ok()) << CheckPlan(in, *s).violations[0];
  }
  {
    const Instance in = BufferExample(0.1, 0.9, true);
    Result<Solution> s = Optimize(in, {.planner = Planner::kJampack});
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    ASSERT_EQ(s->bins.size(), 1u);
    const Placement* c = FindUnit(*s, 1);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->position, (Point{2, 1, 10}));
    EXPECT_DOUBLE_EQ(c->support, 0.95);
    EXPECT_TRUE(CheckPlan(in, *s).ok()) << CheckPlan(in, *s).violations[0];
  }
  {  // Without a buffer the a touch and c rests fully on them.
    const Instance in = BufferExample(0, 0.96, true);
    Result<Solution> s = Optimize(in, {.planner = Planner::kJampack});
    ASSERT_TRUE(s.ok());
    ASSERT_EQ(s->bins.size(), 1u);
    EXPECT_DOUBLE_EQ(FindUnit(*s, 1)->support, 1.0);
  }
}

// Units whose reservation fits no empty bin are unpacked with a reason naming the buffer.
TEST(JampackBuffer, AUnitWhoseReservationFitsNoBinIsUnpacked) {
  InstanceBuilder b;
  b.SetBin({{44, 21, 20}});
  b.AddItem({"a", {20, 20, 10}, 1, 0, Rotation::kNone});  // reservation 22 x 22 > 21
  b.AddItem({"s", {5, 5, 5}, 1, 0, Rotation::kNone});
  b.SetOptions({.min_support = 0, .buffer = 0.1});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  Result<Solution> s = Optimize(*in, {});
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->unpacked.size(), 1u);
  EXPECT_EQ(s->unpacked[0].item, 0);
  EXPECT_NE(s->unpacked[0].reason.find("buffer"), std::string::npos) << s->unpacked[0].reason;
  EXPECT_TRUE(CheckPlan(*in, *s).ok());
}

// Params::accept_placement (the reachability filter of issue 11): bin 20 x 20 x 10, three
// 10 x 10 x 10 units, no rotation. Unfiltered they fill (0, 0), (10, 0), (0, 10). A predicate
// that rejects the quadrant x >= 10, y < 10 makes the second go to (0, 10), the next ICP, and
// the third, whose only ICP in bin 0 is (10, 0), to a new bin.
Instance QuadrantInstance(std::int64_t units) {
  InstanceBuilder b;
  b.SetBin({{20, 20, 10}});
  b.AddItem({"u", {10, 10, 10}, units, 0, Rotation::kNone});
  b.SetOptions({.min_support = 0, .sort_items = false});
  Result<Instance> in = std::move(b).Build();
  EXPECT_TRUE(in.ok());
  return std::move(in).value();
}
bool InRejectedQuadrant(const Box& box) { return box.hi.x > 10 && box.lo.y < 10; }

TEST(JampackPredicate, PlacesAroundARejectedRegion) {
  const Instance in = QuadrantInstance(3);
  Result<Solution> free = Optimize(in, {.planner = Planner::kJampack});
  ASSERT_TRUE(free.ok());
  ASSERT_EQ(free->bins.size(), 1u);

  int rejected = 0;
  Params params;
  params.planner = Planner::kJampack;
  params.jampack.search_orders = 0;  // the paper's pass alone
  params.accept_placement = [&rejected](int, const Box& box, std::span<const Box>) {
    if (!InRejectedQuadrant(box)) return true;
    ++rejected;
    return false;
  };
  Result<Solution> s = Optimize(in, params);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_GE(rejected, 2);
  ASSERT_EQ(s->bins.size(), 2u);
  std::vector<Point> bin0;
  for (const Placement& p : s->bins[0].placements) bin0.push_back(p.position);
  std::sort(bin0.begin(), bin0.end(), [](const Point& a, const Point& b) { return a.y < b.y; });
  EXPECT_EQ(bin0, (std::vector<Point>{{0, 0, 0}, {0, 10, 0}}));
  for (const PackedBin& bin : s->bins) {
    for (const Placement& p : bin.placements) {
      EXPECT_FALSE(InRejectedQuadrant(BoxAt(p.position, p.size)));
    }
  }
  EXPECT_TRUE(s->unpacked.empty());
  EXPECT_TRUE(CheckPlan(in, *s).ok()) << CheckPlan(in, *s).violations[0];

  // With the default search EP-FFD's plan competes (it keeps the order too): its extreme point
  // (10, 10) takes the third unit, so one bin, still clear of the rejected quadrant.
  params.jampack.search_orders = -1;
  Result<Solution> searched = Optimize(in, params);
  ASSERT_TRUE(searched.ok()) << searched.status().ToString();
  ASSERT_EQ(searched->bins.size(), 1u);
  for (const Placement& p : searched->bins[0].placements) {
    EXPECT_FALSE(InRejectedQuadrant(BoxAt(p.position, p.size)));
  }
  EXPECT_TRUE(CheckPlan(in, *searched).ok());
}

// The predicate sees the bin's boxes placed so far: one that refuses any placement over a
// placed box turns a stack of two into two bins.
TEST(JampackPredicate, SeesTheBoxesAlreadyInTheBin) {
  InstanceBuilder b;
  b.SetBin({{10, 10, 20}});
  b.AddItem({"u", {10, 10, 10}, 2, 0, Rotation::kNone});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  for (Planner planner : {Planner::kJampack, Planner::kEpFfd, Planner::kAuto}) {
    Result<Solution> stacked = Optimize(*in, {.planner = planner});
    ASSERT_TRUE(stacked.ok());
    EXPECT_EQ(stacked->bins.size(), 1u);
    Params params;
    params.planner = planner;
    params.accept_placement = [](int, const Box& box, std::span<const Box> placed) {
      for (const Box& p : placed) {
        if (FootprintOverlap(p, box) > 0) return false;
      }
      return true;
    };
    Result<Solution> s = Optimize(*in, params);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    EXPECT_EQ(s->bins.size(), 2u) << EntryOf(planner).name;
    EXPECT_TRUE(CheckPlan(*in, *s).ok());
  }
}

// A unit no empty bin accepts anywhere is unpacked with the caller's reason, not an error.
TEST(JampackPredicate, ReportsUnitsNoEmptyBinAcceptsAsUnpacked) {
  for (Planner planner : {Planner::kJampack, Planner::kEpFfd, Planner::kAuto}) {
    const Instance in = QuadrantInstance(2);
    Params params;
    params.planner = planner;
    params.accept_placement = [](int, const Box&, std::span<const Box>) { return false; };
    params.placement_rejected_reason = "out of reach";
    Result<Solution> s = Optimize(in, params);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    EXPECT_TRUE(s->bins.empty());
    ASSERT_EQ(s->unpacked.size(), 1u);
    EXPECT_EQ(s->unpacked[0].quantity, 2);
    EXPECT_EQ(s->unpacked[0].reason, "out of reach");
    EXPECT_TRUE(CheckPlan(in, *s).ok()) << CheckPlan(in, *s).violations[0];
  }
}

}  // namespace
}  // namespace jp
