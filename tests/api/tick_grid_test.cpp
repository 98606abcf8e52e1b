#include "api/tick_grid.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/order_json.h"

namespace jp::api {
namespace {

TEST(TickGrid, IntegersNeedNoScaling) {
  EXPECT_EQ(ChooseTicksPerUnit({1200, 800, 1000, 400, 300, 200}), 1);
}

TEST(TickGrid, PicksTheSmallestPowerOfTenThatMakesEverySizeWhole) {
  EXPECT_EQ(ChooseTicksPerUnit({10, 0.5}), 10);
  EXPECT_EQ(ChooseTicksPerUnit({10, 0.25}), 100);
  EXPECT_EQ(ChooseTicksPerUnit({10, 0.001}), 1000);
  EXPECT_EQ(ChooseTicksPerUnit({0.1, 0.2, 0.3}), 10);  // 0.3 * 10 is 3 only within tolerance
}

TEST(TickGrid, FallsBackToTheFinestScale) {
  EXPECT_EQ(ChooseTicksPerUnit({1.0 / 3, 10}), 1000);
  EXPECT_EQ(ChooseTicksPerUnit({0.0001, 10}), 1000);
}

TEST(TickGrid, NeverExceedsMaxTicks) {
  // 1e6 * 1000 fits under 2^30; 1.5e6 * 1000 would not.
  EXPECT_EQ(ChooseTicksPerUnit({1e6, 0.001}), 1000);
  EXPECT_EQ(ChooseTicksPerUnit({1.5e6, 0.125}), 100);
}

TEST(TickGrid, WholeValuesAreExactEitherWay) {
  EXPECT_EQ(ItemTicks(0.3, 10), 3);
  EXPECT_EQ(BinTicks(0.3, 10), 3);
  EXPECT_EQ(ItemTicks(0.001, 1000), 1);
  EXPECT_EQ(BinTicks(1e6, 1000), 1000000000);
}

TEST(TickGrid, ItemsRoundUpAndBinsRoundDown) {
  EXPECT_EQ(ItemTicks(1.0 / 3, 1000), 334);
  EXPECT_EQ(BinTicks(1.0 / 3, 1000), 333);
  EXPECT_EQ(ItemTicks(2.0 / 3, 1000), 667);
  EXPECT_EQ(BinTicks(2.0 / 3, 1000), 666);
}

TEST(TickGrid, OrderScalesHalfUnits) {
  api::ValidationErrors errors;
  auto order = ParseOrder(R"({"bin": {"size": [10, 10, 10.5]},
                               "items": [{"sku": "A", "size": [0.5, 1, 2]}]})",
                          &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->ticks_per_unit, 10);
  EXPECT_EQ(order->instance.bin().size, (Dims{100, 100, 105}));
  EXPECT_EQ(order->instance.items()[0].size, (Dims{5, 10, 20}));
}

TEST(TickGrid, OrderScalesThousandths) {
  api::ValidationErrors errors;
  auto order = ParseOrder(R"({"units": "m", "bin": {"size": [1.2, 0.8, 1]},
                               "items": [{"sku": "A", "size": [0.001, 0.25, 0.125]}]})",
                          &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->ticks_per_unit, 1000);
  EXPECT_EQ(order->instance.bin().size, (Dims{1200, 800, 1000}));
  EXPECT_EQ(order->instance.items()[0].size, (Dims{1, 250, 125}));
}

TEST(TickGrid, OrderRoundsThirdsConservatively) {
  api::ValidationErrors errors;
  auto order = ParseOrder(R"({"bin": {"size": [1, 1, 0.3333333333333333]},
                               "items": [{"sku": "A", "size": [0.3333333333333333, 0.5, 0.5]}]})",
                          &errors);
  ASSERT_TRUE(order) << errors.Summary();
  EXPECT_EQ(order->ticks_per_unit, 1000);
  EXPECT_EQ(order->instance.bin().size, (Dims{1000, 1000, 333}));
  EXPECT_EQ(order->instance.items()[0].size, (Dims{334, 500, 500}));
  EXPECT_EQ(order->item_sizes[0][0], 1.0 / 3);  // the true size is kept for the plan
}

}  // namespace
}  // namespace jp::api
