// EP-FFD on the paper's worked example, where it needs a bin more than jampack.
#include <gtest/gtest.h>

#include "core/check/checker.h"

#include "core/optimize.h"
#include "tests/core/planners/table_ii_test_util.h"

namespace jp {
namespace {

TEST(EpFfdTableII, NeedsTwoBins) {
  Result<Solution> s = Optimize(TableIIInstance(), {.planner = Planner::kEpFfd});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->bins.size(), 2u);
  EXPECT_EQ(PositionOf(s->bins[0], 0), (Point{0, 0, 0}));
  EXPECT_EQ(PositionOf(s->bins[0], 1), (Point{0, 4, 0}));
  EXPECT_EQ(PositionOf(s->bins[1], 2), (Point{0, 0, 0}));
}

// Params::accept_placement: the extreme points skip rejected candidates (the quadrant x >= 10,
// y < 10 of a 20 x 20 bin), and the plan stays valid.
TEST(EpFfdPredicate, PlacesAroundARejectedRegion) {
  InstanceBuilder b;
  b.SetBin({{20, 20, 10}});
  b.AddItem({"u", {10, 10, 10}, 5, 0, Rotation::kNone});
  b.SetOptions({.min_support = 0});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  auto rejected = [](const Box& box) { return box.hi.x > 10 && box.lo.y < 10; };
  int calls = 0;
  Params params;
  params.planner = Planner::kEpFfd;
  params.accept_placement = [&](int, const Box& box, std::span<const Box>) {
    ++calls;
    return !rejected(box);
  };
  Result<Solution> s = Optimize(*in, params);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_GT(calls, 5);
  std::int64_t placed = 0;
  for (const PackedBin& bin : s->bins) {
    for (const Placement& p : bin.placements) {
      EXPECT_FALSE(rejected(BoxAt(p.position, p.size)));
      ++placed;
    }
  }
  EXPECT_EQ(placed, 5);
  EXPECT_EQ(s->bins.size(), 2u);  // 3 spots a bin
  EXPECT_TRUE(CheckPlan(*in, *s).ok()) << CheckPlan(*in, *s).violations[0];
}

}  // namespace
}  // namespace jp
