#include "core/planners/heightmap/shaped.h"

#include <gtest/gtest.h>

#include "core/check/checker.h"
#include "core/shape/voxelize.h"

namespace jp {
namespace {

// A pose from its columns: per x (y = 0) the [lowest, highest] occupied voxel, or {-1, -1}.
ShapePose Columns(std::vector<std::array<int, 2>> columns, int nz) {
  ShapePose p;
  p.cells = {static_cast<int>(columns.size()), 1, nz};
  p.occupied.assign(columns.size() * nz, 0);
  for (std::size_t x = 0; x < columns.size(); ++x) {
    p.bottom.push_back(columns[x][0]);
    p.top.push_back(columns[x][1]);
    if (columns[x][0] < 0) continue;
    for (int z = columns[x][0]; z <= columns[x][1]; ++z) {
      p.occupied[x + columns.size() * z] = 1;
      ++p.voxels;
    }
  }
  return p;
}

TEST(ShapedLowestZ, EqB1WithAHandComputedBottomProfile) {
  // An arm over a post: column 0 holds voxels 0..2, column 1 only voxel 2 (H_b = [0, 2]).
  const PoseProfile arm = ProfileOf(Columns({{0, 2}, {2, 2}}, 3), 0, 1);
  EXPECT_EQ(arm.bottom(0, 0), 0);
  EXPECT_EQ(arm.bottom(1, 0), 2);
  EXPECT_EQ(arm.top(1, 0), 3);
  HeightMatrix h(4, 2);
  h << 0, 0,  //
      2, 1,   //
      3, 3,   //
      0, 0;
  // Z = max(H[x, y] - 0, H[x+1, y] - 2).
  EXPECT_EQ(ShapedLowestZ(h, arm, 0, 0), 0);  // max(0, 2 - 2)
  EXPECT_EQ(ShapedLowestZ(h, arm, 1, 0), 2);  // max(2, 3 - 2)
  EXPECT_EQ(ShapedLowestZ(h, arm, 1, 1), 1);  // max(1, 3 - 2)
  EXPECT_EQ(ShapedLowestZ(h, arm, 2, 0), 3);  // max(3, 0 - 2)
  // An empty column is ignored: a gap over the post's top.
  const PoseProfile gap = ProfileOf(Columns({{0, 0}, {-1, -1}, {0, 0}}, 1), 0, 1);
  EXPECT_EQ(ShapedLowestZ(h, gap, 0, 1), 3);  // max(0, -, 3): the right foot on the 3
}

TEST(PackOneShaped, TheArmRestsOnABoxAndTheHeightmapTakesItsTop) {
  std::optional<ShapedBin> bin = NewShapedBin({4, 1, 10}, 1);
  ASSERT_TRUE(bin);
  const PoseProfile post = ProfileOf(Columns({{0, 1}}, 2), 0, 1);
  PlaceShaped(*bin, post, {1, 0, 0}, 1);  // H = [0, 2, 0, 0]
  const PoseProfile arm = ProfileOf(Columns({{0, 2}, {2, 2}}, 3), 0, 1);
  ShapedRules rules;
  rules.max_weight = 100;
  rules.min_support = 1;
  std::optional<ShapedCandidate> c = PackOneShaped(*bin, std::span(&arm, 1), 1, rules);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->at, (Point{0, 0, 0}));  // Eq. B-1 gives 0 at x = 0: the arm lies on the post
  EXPECT_EQ(c->support, 1.0);
  PlaceShaped(*bin, arm, c->at, 1);
  EXPECT_EQ(bin->grid.heights()(0, 0), 3);
  EXPECT_EQ(bin->grid.heights()(1, 0), 3);
  EXPECT_EQ(bin->grid.heights()(2, 0), 0);
}

TEST(PackOneShaped, ComNeedsTheContactHullUnderTheCentroid) {
  // An upside-down L: a post (voxels 0..1) and a two-voxel arm at z = 1; centroid x = 1.25
  // voxels, beyond the post's base [0, 1).
  const PoseProfile l = ProfileOf(Columns({{0, 1}, {1, 1}, {1, 1}}, 2), 0, 1);
  ShapedRules rules;
  rules.max_weight = 100;
  rules.level = StabilityLevel::kCom;
  std::optional<ShapedBin> bin = NewShapedBin({3, 1, 10}, 1);
  ASSERT_TRUE(bin);
  EXPECT_FALSE(PackOneShaped(*bin, std::span(&l, 1), 1, rules));  // it would tip over
  rules.level = StabilityLevel::kSupport;
  EXPECT_TRUE(PackOneShaped(*bin, std::span(&l, 1), 1, rules));
  // A box of height 1 under the arm's far end: the contacts span [0, 3), the centroid inside.
  PlaceShaped(*bin, ProfileOf(Columns({{0, 0}}, 1), 0, 1), {2, 0, 0}, 1);
  rules.level = StabilityLevel::kCom;
  std::optional<ShapedCandidate> c = PackOneShaped(*bin, std::span(&l, 1), 1, rules);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->at, (Point{0, 0, 0}));
}

TEST(PackOneShaped, SupportIsTheShareOfBaseVoxelsOnATop) {
  std::optional<ShapedBin> bin = NewShapedBin({4, 1, 10}, 1);
  ASSERT_TRUE(bin);
  PlaceShaped(*bin, ProfileOf(Columns({{0, 0}, {0, 0}, {0, 0}}, 1), 0, 1), {0, 0, 0}, 1);
  // H = [1, 1, 1, 0]: a flat 4-voxel bar over x = 0..3 rests on 3 of its 4 base voxels.
  const PoseProfile bar = ProfileOf(Columns({{0, 0}, {0, 0}, {0, 0}, {0, 0}}, 1), 0, 1);
  ShapedRules rules;
  rules.max_weight = 100;
  rules.min_support = 0.75;
  std::optional<ShapedCandidate> c = PackOneShaped(*bin, std::span(&bar, 1), 1, rules);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->support, 0.75);
  EXPECT_EQ(c->at.z, 1);
  rules.min_support = 0.8;
  EXPECT_FALSE(PackOneShaped(*bin, std::span(&bar, 1), 1, rules));
}

TEST(NewShapedBin, RefusesAVoxelThatWouldCoarsenTheGrid) {
  EXPECT_FALSE(NewShapedBin({1000, 10, 10}, 1));  // 1000 cells > kMaxHeightmapCells
  EXPECT_TRUE(NewShapedBin({400, 10, 10}, 1));
}

Instance ShapedOrder(StabilityLevel level, Params* params = nullptr) {
  auto shaped = [](std::string sku, Primitive p, std::int64_t quantity) {
    Result<Shape> shape = BuildShape(PrimitiveSource(p), 2);
    EXPECT_TRUE(shape.ok()) << shape.status().message();
    ItemType item{std::move(sku), shape->poses[0].Extent(2), quantity, 1.0, Rotation::kNone};
    item.shape = std::make_shared<const Shape>(std::move(shape).value());
    return item;
  };
  Primitive torus{PrimitiveKind::kTorus, 10};
  torus.tube = 4;
  Primitive l{PrimitiveKind::kLBlock};
  l.size = {16, 8, 12};
  l.thickness = 4;
  PackingOptions options;
  options.stability.level = level;
  InstanceBuilder builder;
  builder.SetBin({{60, 40, 40}})
      .AddItem(shaped("can", {PrimitiveKind::kCylinder, 8, 20}, 4))
      .AddItem(shaped("ball", {PrimitiveKind::kSphere, 7}, 2))
      .AddItem(shaped("ring", torus, 2))
      .AddItem(shaped("ell", l, 3))
      .AddItem({"box", {10, 9, 5}, 2, 1.0, Rotation::kAny})
      .SetOptions(options);
  Result<Instance> in = std::move(builder).Build();
  EXPECT_TRUE(in.ok()) << in.status().message();
  if (params) params->planner = Planner::kHeightmap;
  return std::move(in).value();
}

TEST(PackShapedHeightmap, PlansThatTheCheckerPassesAtSupportAndCom) {
  for (StabilityLevel level : {StabilityLevel::kSupport, StabilityLevel::kCom}) {
    Params params;
    const Instance in = ShapedOrder(level, &params);
    Result<Solution> plan = Optimize(in, params);
    ASSERT_TRUE(plan.ok()) << plan.status().message();
    std::int64_t placed = 0;
    for (const PackedBin& b : plan->bins) placed += static_cast<std::int64_t>(b.placements.size());
    EXPECT_EQ(placed, 13);  // all fit one 60 x 40 x 40 bin
    EXPECT_TRUE(plan->unpacked.empty());
    const CheckReport report = CheckPlan(in, *plan);
    EXPECT_TRUE(report.ok()) << report.violations.front();
    // Rounded up to voxels: the 10 x 9 x 5 box is 10 x 10 x 6 in the plan.
    for (const Placement& p : plan->bins[0].placements) {
      if (p.item == 4) {
        EXPECT_EQ(p.size[0] * p.size[1] * p.size[2], 10 * 10 * 6);
      }
    }
  }
}

TEST(PackShapedHeightmap, OtherPlannersAndEquilibriumAreNotOffered) {
  Params params;
  const Instance in = ShapedOrder(StabilityLevel::kSupport, &params);
  params.planner = Planner::kJampack;
  Result<Solution> plan = Optimize(in, params);
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.status().message().find("heightmap"), std::string::npos);
  Params eq;
  eq.planner = Planner::kHeightmap;
  const Instance at_eq = ShapedOrder(StabilityLevel::kEquilibrium);
  EXPECT_FALSE(Optimize(at_eq, eq).ok());
}

}  // namespace
}  // namespace jp
