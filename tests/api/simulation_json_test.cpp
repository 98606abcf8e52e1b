// The plan's "simulation" member: each bin simulated on the order's grid, figures per unit.
#include "api/simulation_json.h"

#include <gtest/gtest.h>

namespace jp::api {
namespace {

Order OrderOf(const char* text) {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(text, &errors);
  EXPECT_TRUE(order.has_value()) << errors.Summary();
  return order ? *order : Order{};
}

// Two 400x400x200 mm boxes of 10 kg; the second on the first, shifted by `shift` mm along x.
Solution TwoBoxes(const Order& order, Length shift) {
  const Length t = static_cast<Length>(order.ticks_per_unit);
  Solution s;
  PackedBin bin;
  bin.placements.push_back(Placement{0, 0, {0, 0, 0}, {400 * t, 400 * t, 200 * t}, 0});
  bin.placements.push_back(
      Placement{0, 1, {shift * t, 0, 200 * t}, {400 * t, 400 * t, 200 * t}, 1});
  s.bins.push_back(bin);
  return s;
}

constexpr const char* kOrder = R"({"bin":{"size":[1200,800,1000]},
  "items":[{"sku":"A","size":[400,400,200],"quantity":2,"weight":10}]})";

TEST(SimulationJsonTest, MetresPerTickFollowsTheUnits) {
  Order order;
  order.ticks_per_unit = 2;
  order.units = "mm";
  EXPECT_DOUBLE_EQ(MetresPerTick(order), 0.0005);
  order.units = "cm";
  EXPECT_DOUBLE_EQ(MetresPerTick(order), 0.005);
  order.units = "m";
  EXPECT_DOUBLE_EQ(MetresPerTick(order), 0.5);
  order.units = "in";
  EXPECT_DOUBLE_EQ(MetresPerTick(order), 0.0127);
}

TEST(SimulationJsonTest, AStableStackMovesNothing) {
  const Order order = OrderOf(kOrder);
  sim::Settings settings;
  settings.shake_g = 0.1;
  Result<std::vector<BinSimulation>> bins = SimulateBins(order, TwoBoxes(order, 0), settings);
  ASSERT_TRUE(bins.ok()) << bins.status().ToString();
  const nlohmann::ordered_json doc = SimulationToJson(*bins, settings);
  EXPECT_EQ(doc["settings"]["shake_g"], 0.1);
  EXPECT_EQ(doc["settings"]["moved_mm"], 10.0);
  EXPECT_EQ(doc["moved_settle"], 0);
  EXPECT_EQ(doc["moved_shake"], 0);
  ASSERT_EQ(doc["bins"].size(), 1u);
  const auto& bin = doc["bins"][0];
  EXPECT_TRUE(bin["settle"]["moved"].empty());
  EXPECT_LT(bin["settle"]["max_displacement_mm"].get<double>(), 1);
  EXPECT_TRUE(bin["shake"].is_object());
  ASSERT_EQ(bin["units"].size(), 2u);
  EXPECT_EQ(bin["units"][0]["sequence"], 0);
  EXPECT_EQ(bin["units"][1]["sequence"], 1);
  EXPECT_TRUE(bin["units"][1]["shake_displacement_mm"].is_number());
}

TEST(SimulationJsonTest, AnOverhangFallsAndIsNamedBySequence) {
  const Order order = OrderOf(kOrder);
  sim::Settings settings;
  settings.shake_g = 0;
  Result<std::vector<BinSimulation>> bins = SimulateBins(order, TwoBoxes(order, 250), settings);
  ASSERT_TRUE(bins.ok()) << bins.status().ToString();
  const nlohmann::ordered_json doc = SimulationToJson(*bins, settings);
  EXPECT_EQ(doc["moved_settle"], 1);
  EXPECT_TRUE(doc["moved_shake"].is_null());
  const auto& bin = doc["bins"][0];
  EXPECT_EQ(bin["settle"]["moved"], nlohmann::ordered_json::array({1}));
  EXPECT_GT(bin["settle"]["max_displacement_mm"].get<double>(), 10);
  EXPECT_TRUE(bin["shake"].is_null());
  EXPECT_TRUE(bin["units"][1]["shake_displacement_mm"].is_null());
}

TEST(SimulationJsonTest, SimulateErrorsNameTheBin) {
  const Order order = OrderOf(kOrder);
  sim::Settings settings;
  settings.shake_g = 2;  // beyond Simulate's bound
  Result<std::vector<BinSimulation>> bins = SimulateBins(order, TwoBoxes(order, 0), settings);
  ASSERT_FALSE(bins.ok());
  EXPECT_EQ(bins.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(bins.status().message().rfind("bin 0: ", 0), 0u) << bins.status().message();
}

}  // namespace
}  // namespace jp::api
