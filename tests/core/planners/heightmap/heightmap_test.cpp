// The heightmap planner through Optimize (offline, 1-bounded) and its online form: every plan
// passes the independent checker at the order's level. Deterministic; a failure names its seed.
// The property run's count: JP_HEIGHTMAP_ORDERS (default kOrders).
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/check/checker.h"
#include "core/optimize.h"
#include "core/planners/online.h"
#include "core/planners/registry.h"
#include "tests/core/random_orders.h"

namespace jp {
namespace {

using random_orders::MakePalletOrder;
using random_orders::MakeRandomOrder;
using random_orders::RandomOrder;
using random_orders::RandomPalletSpec;

constexpr int kOrders = 1000;

int Orders() {
  const char* s = std::getenv("JP_HEIGHTMAP_ORDERS");
  return s && *s ? std::atoi(s) : kOrders;
}

TEST(Heightmap, ThePlannerIsRegistered) {
  ASSERT_NE(FindPlanner("heightmap"), nullptr);
  EXPECT_EQ(FindPlanner("heightmap")->planner, Planner::kHeightmap);
}

TEST(Heightmap, TallItemIsLaidDownByTheFallback) {
  InstanceBuilder b;
  b.SetBin(BinType{{10, 10, 4}});
  ItemType item;
  item.sku = "tall";
  item.size = {6, 2, 5};
  item.rotation = Rotation::kAny;
  item.quantity = 2;
  b.AddItem(item);
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  Result<Solution> s = Optimize(*in, {.planner = Planner::kHeightmap});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->bins.size(), 1u);
  ASSERT_EQ(s->bins[0].placements.size(), 2u);
  for (const Placement& p : s->bins[0].placements) EXPECT_LE(p.size[2], 4);
  EXPECT_TRUE(CheckPlan(*in, *s).ok());
}

TEST(Heightmap, OneBinOpenAtATime) {
  // Nine 5 x 5 x 5 cubes, a 10 x 10 x 10 bin takes eight: the ninth opens a second bin.
  InstanceBuilder b;
  b.SetBin(BinType{{10, 10, 10}});
  ItemType item;
  item.sku = "cube";
  item.size = {5, 5, 5};
  item.quantity = 9;
  b.AddItem(item);
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  Result<Solution> s = Optimize(*in, {.planner = Planner::kHeightmap});
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->bins.size(), 2u);
  EXPECT_EQ(s->bins[0].placements.size(), 8u);
  EXPECT_TRUE(CheckPlan(*in, *s).ok());
}

TEST(Heightmap, PropertyRandomOrdersPassTheChecker) {
  const int orders = Orders();
  for (int k = 0; k < orders; ++k) {
    const std::uint64_t seed = 100000 + k;
    const RandomOrder order = MakeRandomOrder(seed);
    ASSERT_TRUE(order.valid) << order.description;
    Params params{.planner = Planner::kHeightmap};
    params.heightmap.candidates = 1 + static_cast<int>(seed % 3) * 50;
    Result<Solution> s = Optimize(order.instance, params);
    ASSERT_TRUE(s.ok()) << order.description << ": " << s.status().ToString();
    const CheckReport report = CheckPlan(order.instance, *s);
    ASSERT_TRUE(report.ok()) << order.description;
  }
}

class HeightmapLevels : public testing::TestWithParam<StabilityLevel> {};

TEST_P(HeightmapLevels, PalletOrdersPassTheCheckerAtTheirLevel) {
  const int orders = GetParam() == StabilityLevel::kEquilibrium ? 20 : 40;
  for (int k = 0; k < orders; ++k) {
    const std::uint64_t seed = 200000 + k;
    const RandomOrder order =
        MakePalletOrder(seed, RandomPalletSpec(seed, {.level = GetParam()}, 5, 40));
    ASSERT_TRUE(order.valid) << order.description;
    Result<Solution> s = Optimize(order.instance, {.planner = Planner::kHeightmap});
    ASSERT_TRUE(s.ok()) << order.description << ": " << s.status().ToString();
    const CheckReport report = CheckPlan(order.instance, *s);
    ASSERT_TRUE(report.ok()) << order.description;
  }
}

INSTANTIATE_TEST_SUITE_P(Levels, HeightmapLevels,
                         testing::Values(StabilityLevel::kSupport, StabilityLevel::kCom,
                                         StabilityLevel::kEquilibrium));

TEST(Heightmap, OnlineFormPlacesUnitByUnitAndRefusesWhenFull) {
  const BinType bin{{10, 10, 10}};
  std::unique_ptr<OnlinePlanner> online = MakeHeightmapOnline(bin, PackingOptions{});
  EXPECT_EQ(online->OpenBin(), 0);
  ItemType cube;
  cube.size = {5, 5, 5};
  for (int k = 0; k < 8; ++k) {
    auto p = online->Propose(cube, {}, {});
    ASSERT_TRUE(p) << k;
    EXPECT_EQ(p->bin, 0);
    if (k == 0) EXPECT_EQ(p->at, (Point{0, 0, 0}));
    online->Commit(cube, *p);
  }
  EXPECT_FALSE(online->Propose(cube, {}, {}));
  online->CloseBin(0);
  EXPECT_EQ(online->OpenBin(), 1);
  auto p = online->Propose(cube, {}, {});
  ASSERT_TRUE(p);
  EXPECT_EQ(p->bin, 1);
  EXPECT_EQ(online->Contents(0).boxes().size(), 8u);
}

}  // namespace
}  // namespace jp
