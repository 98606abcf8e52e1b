// The palletizing score of a plan: per pallet, their mean, and the plan report's fields.
#include "api/score_json.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace jp::api {
namespace {

// An order whose bin is a pallet (made so here rather than through the order's bin.kind).
Order PalletOrder(const std::string& json_text, bool pallet = true) {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(json_text, &errors);
  EXPECT_TRUE(order) << errors.Summary();
  if (!order) return {};
  BinType bin = order->instance.bin();
  if (pallet) bin.kind = BinKind::kPallet;
  InstanceBuilder builder;
  builder.SetBin(bin).SetOptions(order->instance.options());
  for (const ItemType& item : order->instance.items()) builder.AddItem(item);
  Result<Instance> instance = std::move(builder).Build();
  EXPECT_TRUE(instance.ok());
  order->instance = std::move(instance).value();
  return std::move(*order);
}

const char* kOrder = R"({"units":"cm","bin":{"size":[10,10,10]},
    "items":[{"sku":"A","size":[10,10,5],"quantity":4,"weight":2}]})";

// Two pallets of one 10x10x5 box each; two units unpacked.
Solution TwoPallets() {
  Solution s;
  for (int b = 0; b < 2; ++b) {
    PackedBin bin;
    bin.placements = {{.item = 0, .unit = b, .position = {0, 0, 0}, .size = {10, 10, 5}}};
    s.bins.push_back(bin);
  }
  s.unpacked = {{0, 2, "test"}};
  return s;
}

TEST(ScoreConfigFor, OverhangTaperIsTenMillimetres) {
  EXPECT_DOUBLE_EQ(ScoreConfigFor(PalletOrder(kOrder)).overhang.taper, 1);  // 1 tick = 1 cm
  EXPECT_DOUBLE_EQ(ScoreConfigFor(PalletOrder(R"({"bin":{"size":[1000,800,1000]},
          "items":[{"sku":"A","size":[400.5,300,200]}]})"))
                       .overhang.taper,
                   100);  // 0.1 mm ticks
}

// Each pallet counts the plan's unpacked units as missing: 1 / (1 + 2).
TEST(ScorePlan, EveryPalletAndTheMean) {
  const PlanScore score = ScorePlan(PalletOrder(kOrder), TwoPallets());
  ASSERT_EQ(score.pallets.size(), 2u);
  for (const PalletScore& p : score.pallets) {
    EXPECT_EQ(p.missing, 2);
    EXPECT_DOUBLE_EQ(p.right_stuff, 1.0 / 3);
  }
  EXPECT_NEAR(score.mean, 100.0 / 3 * (5 + 1.0 / 3) / 6, 1e-9);
}

TEST(PlanToJson, PalletPlansCarryTheirScore) {
  const Order order = PalletOrder(kOrder);
  const nlohmann::ordered_json plan = PlanToJson(order, TwoPallets(), Planner::kJampack, 1);
  const auto& bin = plan["bins"][0];
  ASSERT_TRUE(bin.contains("score"));
  EXPECT_EQ(bin["score"]["boxes"], 1);
  EXPECT_EQ(bin["score"]["missing"], 2);
  EXPECT_EQ(bin["score"]["height"], 5);  // cm, the order's units
  EXPECT_EQ(bin["score"]["overhang"]["value"], 1);
  EXPECT_EQ(bin["score"]["cog"], nlohmann::ordered_json({5, 5, 2.5}));
  EXPECT_DOUBLE_EQ(bin["score"]["score"].get<double>(), 29.62963);
  const auto& stats = plan["stats"]["score"];
  EXPECT_DOUBLE_EQ(stats["mean"].get<double>(), 29.62963);
  EXPECT_EQ(stats["pallets"].size(), 2u);
  // The score comes before the placements, the stats' score last.
  std::vector<std::string> keys;
  for (const auto& [key, value] : bin.items()) keys.push_back(key);
  EXPECT_EQ(keys.back(), "placements");

  // A bin that is not a pallet has no score.
  const nlohmann::ordered_json box =
      PlanToJson(PalletOrder(kOrder, false), TwoPallets(), Planner::kJampack, 1);
  EXPECT_FALSE(box["bins"][0].contains("score"));
  EXPECT_FALSE(box["stats"].contains("score"));
}

TEST(PalletScoreToJson, ErrorsAreCountedByKind) {
  const Order order = PalletOrder(kOrder);
  Solution s = TwoPallets();
  s.bins[0].placements.push_back(
      {.item = 0, .unit = 2, .position = {0, 0, 3}, .size = {10, 10, 5}, .sequence = 1});
  const PlanScore score = ScorePlan(order, s);
  const nlohmann::ordered_json j = PalletScoreToJson(order, score.pallets[0]);
  EXPECT_EQ(j["errors"], 2);  // intersects, and rests on nothing at z = 3
  EXPECT_EQ(j["error_kinds"]["intersects"], 1);
  EXPECT_EQ(j["error_kinds"]["support"], 1);
  EXPECT_EQ(j["error_messages"].size(), 2u);
}

}  // namespace
}  // namespace jp::api
