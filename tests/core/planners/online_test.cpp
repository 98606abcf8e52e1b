// The item-at-a-time interface on the paper's Table II (tests/core/planners/jampack/
// jampack_test.cpp has the same example for Optimize and FreeSpace) and against Optimize.
#include "core/planners/online.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <tuple>

#include "../plan_compare.h"
#include "../random_orders.h"
#include "core/optimize.h"

namespace jp {
namespace {

const ItemType kRed{"red", {4, 4, 8}, 1, 0, Rotation::kNone};
const ItemType kBlue{"blue", {8, 4, 4}, 1, 0, Rotation::kNone};
const ItemType kGreen{"green", {4, 8, 4}, 1, 0, Rotation::kNone};
const PackingOptions kNoSupportRule{.min_support = 0.0, .sort_items = false};

Box B(Length x0, Length y0, Length z0, Length x1, Length y1, Length z1) {
  return {{x0, y0, z0}, {x1, y1, z1}};
}

std::vector<Box> Sorted(std::vector<Box> boxes) {
  std::sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) {
    return std::tie(a.lo.x, a.lo.y, a.lo.z, a.hi.x, a.hi.y, a.hi.z) <
           std::tie(b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z);
  });
  return boxes;
}

// Proposes and commits one unit, opening a bin when none of the open ones takes it.
OnlinePlacement Feed(OnlinePlanner& planner, const ItemType& item,
                     std::span<const ItemType> lookahead = {}) {
  std::optional<OnlinePlacement> p = planner.Propose(item, lookahead, {});
  if (!p) {
    planner.OpenBin();
    p = planner.Propose(item, lookahead, {});
  }
  EXPECT_TRUE(p.has_value()) << item.sku << " fits no empty bin";
  if (!p) return {};
  planner.Commit(item, *p);
  return *p;
}

TEST(OnlineJampack, ReproducesTableIIStepByStep) {
  std::unique_ptr<OnlinePlanner> planner = MakeJampackOnline({{10, 10, 10}}, kNoSupportRule);
  EXPECT_FALSE(planner->Propose(kRed, {}, {}));  // no open bin yet: "does not fit"
  EXPECT_EQ(planner->OpenBin(), 0);

  const std::vector<ItemType> after_red = {kBlue, kGreen};
  OnlinePlacement red = Feed(*planner, kRed, after_red);
  EXPECT_EQ(red.bin, 0);
  EXPECT_EQ(red.at, (Point{0, 0, 0}));
  EXPECT_EQ(red.size, (Dims{4, 4, 8}));
  EXPECT_EQ(Sorted(planner->Space(0)->boxes()),
            Sorted({B(4, 0, 0, 10, 10, 10), B(0, 4, 0, 10, 10, 10), B(0, 0, 8, 10, 10, 10)}));

  OnlinePlacement blue = Feed(*planner, kBlue, std::span(after_red).subspan(1));
  EXPECT_EQ(blue.bin, 0);
  EXPECT_EQ(blue.at, (Point{0, 4, 0}));
  EXPECT_EQ(Sorted(planner->Space(0)->boxes()),
            Sorted({B(4, 0, 0, 10, 4, 10), B(0, 0, 8, 10, 10, 10), B(8, 0, 0, 10, 10, 10),
                    B(0, 8, 0, 10, 10, 10), B(0, 4, 4, 10, 10, 10), B(4, 0, 4, 10, 10, 10)}));

  OnlinePlacement green = Feed(*planner, kGreen);
  EXPECT_EQ(green.bin, 0);
  EXPECT_EQ(green.at, (Point{4, 0, 4}));
  EXPECT_EQ(Sorted(planner->Space(0)->boxes()),
            Sorted({B(4, 0, 0, 10, 4, 4), B(0, 0, 8, 10, 10, 10), B(8, 0, 0, 10, 10, 10),
                    B(0, 8, 0, 10, 10, 10), B(0, 4, 4, 4, 10, 10)}));
  EXPECT_EQ(planner->Contents(0).boxes().size(), 3u);
  EXPECT_EQ(planner->OpenBins(), std::vector<int>{0});
}

TEST(OnlineJampack, ProposingChangesNothingAndClosedBinsTakeNoMore) {
  std::unique_ptr<OnlinePlanner> planner = MakeJampackOnline({{10, 10, 10}}, kNoSupportRule);
  planner->OpenBin();
  const std::vector<Box> empty = planner->Space(0)->boxes();
  ASSERT_TRUE(planner->Propose(kRed, {}, {}));
  EXPECT_EQ(planner->Space(0)->boxes(), empty);
  EXPECT_TRUE(planner->Contents(0).boxes().empty());
  planner->CloseBin(0);
  EXPECT_FALSE(planner->Propose(kRed, {}, {}));
  EXPECT_TRUE(planner->OpenBins().empty());
  EXPECT_EQ(planner->OpenBin(), 1);
  EXPECT_EQ(Feed(*planner, kRed).bin, 1);
}

TEST(OnlineEpFfd, ReproducesTableIIWithEpFfdsTwoBins) {
  std::unique_ptr<OnlinePlanner> planner = MakeEpFfdOnline({{10, 10, 10}}, kNoSupportRule);
  planner->OpenBin();
  EXPECT_EQ(Feed(*planner, kRed).at, (Point{0, 0, 0}));
  EXPECT_EQ(Feed(*planner, kBlue).at, (Point{0, 4, 0}));
  OnlinePlacement green = Feed(*planner, kGreen);  // no extreme point of bin 0 takes it
  EXPECT_EQ(green.bin, 1);
  EXPECT_EQ(green.at, (Point{0, 0, 0}));
  EXPECT_EQ(planner->Space(0), nullptr);  // EP-FFD keeps extreme points, not maximal boxes
}

// Fed the units in Optimize's order (keep_order), first fit online gives Optimize's plan.
TEST(OnlineJampack, MatchesOptimizesSinglePassOnRandomOrders) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    random_orders::RandomOrder order = random_orders::MakeRandomOrder(seed, {.max_units = 60});
    ASSERT_TRUE(order.valid);
    InstanceBuilder b;
    b.SetBin(order.instance.bin());
    for (const ItemType& it : order.instance.items()) b.AddItem(it);
    PackingOptions options = order.instance.options();
    options.sort_items = false;
    b.SetOptions(options);
    const Instance in = std::move(b).Build().value();
    Params params{.planner = Planner::kJampack};
    params.jampack.search_orders = 0;
    Result<Solution> offline = Optimize(in, params);
    ASSERT_TRUE(offline.ok());

    std::unique_ptr<OnlinePlanner> online = MakeJampackOnline(in.bin(), in.options());
    std::vector<PackedBin> bins;
    for (int i = 0; i < static_cast<int>(in.items().size()); ++i) {
      const ItemType& item = in.items()[i];
      for (std::int64_t u = 0; u < item.quantity; ++u) {
        std::optional<OnlinePlacement> p = online->Propose(item, {}, {});
        if (!p) {
          online->OpenBin();
          p = online->Propose(item, {}, {});
          if (!p) break;  // fits no empty bin: Optimize lists it as unpacked
          bins.emplace_back();
        }
        online->Commit(item, *p);
        bins[p->bin].placements.push_back({i, u, p->at, p->size, 0, p->support});
      }
    }
    EXPECT_EQ(testing_plans::Layout(bins), testing_plans::Layout(offline->bins))
        << order.description;
  }
}

}  // namespace
}  // namespace jp
