#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/json_print.h"
#include "api/order_json.h"
#include "api/plan_verify.h"

namespace jp::api {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

Order MustParse(const std::string& text) {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(text, &errors);
  EXPECT_TRUE(order) << errors.Summary();
  return order ? *order : Order{};
}

// Bin 10 x 10 x 5 cm, tick 0.1 cm; B repeats its sku with another size.
Order TwoItemOrder() {
  return MustParse(R"({"order_id": "PO-7", "units": "cm", "bin": {"size": [10, 10, 5]},
      "items": [{"sku": "A", "size": [4, 4, 2.5], "quantity": 2, "weight": 1.5},
                {"sku": "B", "size": [2, 3, 4], "rotation": "upright", "weight": 2},
                {"sku": "B", "size": [1, 1, 1], "quantity": 3},
                {"sku": "C", "size": [20, 20, 20]}]})");
}

Placement At(int item, std::int64_t unit, Point p, Dims size, int sequence, double support = 1) {
  Placement out;
  out.item = item;
  out.unit = unit;
  out.position = p;
  out.size = size;
  out.sequence = sequence;
  out.support = support;
  return out;
}

Solution TwoItemSolution() {
  Solution s;
  PackedBin bin;
  // Listed out of sequence on purpose: the plan lists them in sequence order.
  bin.placements.push_back(At(1, 0, {0, 80, 0}, {30, 20, 40}, 2));  // B turned about z
  bin.placements.push_back(At(0, 0, {0, 0, 0}, {40, 40, 25}, 0));
  bin.placements.push_back(At(0, 1, {0, 0, 25}, {40, 25, 40}, 1, 0.625));  // A on its side
  s.bins.push_back(bin);
  PackedBin second;
  for (int u = 0; u < 3; ++u)
    second.placements.push_back(At(2, u, {20 * u, 0, 0}, {10, 10, 10}, u));
  s.bins.push_back(second);
  s.unpacked.push_back({3, 1, "larger than the bin in every allowed rotation"});
  s.volume_lower_bound = 1;
  s.top_down_buildable = true;
  return s;
}

TEST(PlanToJson, StatesTheWinningVariantOnlyWhenThereIsOne) {
  Order order = TwoItemOrder();
  json plain = PlanToJson(order, TwoItemSolution(), Planner::kJampack, 1);
  EXPECT_FALSE(plain["stats"].contains("variant"));
  Solution layered = TwoItemSolution();
  layered.variant = "area,turn0,whole,articles-as-given,layers,spread";
  json plan = PlanToJson(order, layered, Planner::kLayered, 1);
  EXPECT_EQ(plan["planner"], "layered");
  EXPECT_EQ(plan["stats"]["variant"], layered.variant);
}

TEST(PlanToJson, StatesTheQuasiOnlineDecisionsForThatPlannerOnly) {
  Order order = TwoItemOrder();
  Solution s = TwoItemSolution();
  s.decision_stats = {
      .decisions = 4, .fallbacks = 1, .planner_calls = 7, .max_ms = 2.5, .total_ms = 6};
  json plan = PlanToJson(order, s, Planner::kQuasiOnline, 1);
  EXPECT_EQ(plan["planner"], "quasi-online");
  const json& q = plan["stats"]["quasi_online"];
  EXPECT_EQ(q["decisions"], 4);
  EXPECT_EQ(q["fallbacks"], 1);
  EXPECT_EQ(q["planner_calls"], 7);
  EXPECT_EQ(q["mean_decision_ms"], 1.5);
  EXPECT_EQ(q["max_decision_ms"], 2.5);
  EXPECT_FALSE(PlanToJson(order, s, Planner::kJampack, 1)["stats"].contains("quasi_online"));
}

TEST(PlanToJson, WritesTheContract) {
  Order order = TwoItemOrder();
  ASSERT_EQ(order.ticks_per_unit, 10);
  json plan = PlanToJson(order, TwoItemSolution(), Planner::kEpFfd, 3.25);
  EXPECT_EQ(plan["planner"], "ep-ffd");
  EXPECT_EQ(plan["order_id"], "PO-7");
  EXPECT_EQ(plan["units"], "cm");
  ASSERT_EQ(plan["bins"].size(), 2u);
  const json& bin = plan["bins"][0];
  EXPECT_EQ(bin["index"], 0);
  EXPECT_EQ(bin["size"], json({10, 10, 5}));
  EXPECT_EQ(bin["weight"], 5);
  EXPECT_EQ(bin["utilization"], json(0.208));  // (40 + 40 + 24) / 500 cm^3
  const json& placements = bin["placements"];
  ASSERT_EQ(placements.size(), 3u);
  EXPECT_EQ(placements[0]["sequence"], 0);
  EXPECT_EQ(placements[1]["sequence"], 1);
  EXPECT_EQ(placements[2]["sequence"], 2);
  EXPECT_EQ(placements[1]["position"], json({0, 0, 2.5}));
  EXPECT_EQ(placements[1]["size"], json({4, 2.5, 4}));
  EXPECT_EQ(placements[1]["support"], 0.625);
  EXPECT_EQ(placements[2]["sku"], "B");
  EXPECT_EQ(placements[2]["unit"], 0);
  EXPECT_EQ(placements[2]["position"], json({0, 8, 0}));
  EXPECT_EQ(placements[2]["size"], json({3, 2, 4}));
  EXPECT_TRUE(placements[2]["position"][0].is_number_integer());
  ASSERT_EQ(plan["unpacked"].size(), 1u);
  EXPECT_EQ(plan["unpacked"][0],
            json({{"sku", "C"},
                  {"size", {20, 20, 20}},
                  {"quantity", 1},
                  {"reason", "larger than the bin in every allowed rotation"}}));
  const json& stats = plan["stats"];
  EXPECT_EQ(stats["bins"], 2);
  EXPECT_EQ(stats["units"], 7);
  EXPECT_EQ(stats["placed"], 6);
  EXPECT_EQ(stats["volume_lower_bound"], 1);
  EXPECT_EQ(stats["top_down_buildable"], true);
  EXPECT_EQ(stats["elapsed_ms"], 3.25);
}

TEST(PlanToJson, RoundedSizesAreReportedAsUsed) {
  // Items round up and the bin rounds down to the 0.001 grid; the plan states those sizes, so
  // that positions and sizes agree in the plan's own numbers (README "Exact geometry").
  Order order = MustParse(R"({"bin": {"size": [1.00059, 1, 1]},
      "items": [{"sku": "T", "size": [0.3333333333333333, 0.5, 0.25]},
                {"sku": "U", "size": [2, 2, 2.00001]}]})");
  ASSERT_EQ(order.instance.items()[0].size, (Dims{334, 500, 250}));
  Solution s;
  s.bins.push_back({{At(0, 0, {0, 0, 0}, {500, 334, 250}, 0)}});
  s.unpacked.push_back({1, 1, "larger than the bin in every allowed rotation"});
  json plan = PlanToJson(order, s, Planner::kJampack, 0);
  EXPECT_EQ(plan["bins"][0]["size"], json({1, 1, 1}));
  EXPECT_EQ(plan["bins"][0]["placements"][0]["size"], json({0.5, 0.334, 0.25}));
  EXPECT_EQ(plan["unpacked"][0]["size"], json({2, 2, 2.001}));
}

TEST(PlanToJson, KeysComeInTheReadmeOrder) {
  Order order = TwoItemOrder();
  const std::string text = PlanToJson(order, TwoItemSolution(), Planner::kJampack, 1).dump();
  EXPECT_EQ(text.rfind(R"({"planner":"jampack","order_id":"PO-7","units":"cm","bins":[)"
                       R"({"index":0,"size":[10,10,5],"utilization":0.208,"weight":5,)"
                       R"("cog":[0,0,0],"placements":[{"sku":"A","unit":0,"position":[0,0,0],)"
                       R"("size":[4,4,2.5],"sequence":0,"support":1.0,"com_margin":0,"load":0},)",
                       0),
            0u)
      << text;
  EXPECT_NE(text.find(R"("unpacked":[{"sku":"C","size":[20,20,20],"quantity":1,"reason":)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(R"("stats":{"bins":2,"units":7,"placed":6,"utilization":)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(R"(,"volume_lower_bound":1,"top_down_buildable":true,"elapsed_ms":1},)"
                      R"("stability":{"level":"support","com_margin":5,"friction":0.5,)"
                      R"("lateral_g":0,"lp_solves":0,"lp_ms":0}})"),
            std::string::npos)
      << text;
}

void ExpectSamePlacement(const Placement& a, const Placement& b) {
  EXPECT_EQ(a.item, b.item);
  EXPECT_EQ(a.unit, b.unit);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.size, b.size);
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.support, b.support);
}

TEST(ParsePlan, RoundTripsPlanToJson) {
  Order order = TwoItemOrder();
  Solution original = TwoItemSolution();
  // Round trip through text, as `jampacker check` sees it.
  json plan = json::parse(PlanToJson(order, original, Planner::kJampack, 1).dump());
  ValidationErrors errors;
  std::optional<Solution> back = ParsePlan(order, plan, &errors);
  ASSERT_TRUE(back) << errors.Summary();
  ASSERT_EQ(back->bins.size(), 2u);
  const auto& placed = back->bins[0].placements;
  ASSERT_EQ(placed.size(), 3u);
  // Read back in the plan's (sequence) order.
  ExpectSamePlacement(placed[0], original.bins[0].placements[1]);
  ExpectSamePlacement(placed[1], original.bins[0].placements[2]);
  ExpectSamePlacement(placed[2], original.bins[0].placements[0]);
  for (int u = 0; u < 3; ++u) {
    ExpectSamePlacement(back->bins[1].placements[u], original.bins[1].placements[u]);
  }
  ASSERT_EQ(back->unpacked.size(), 1u);
  EXPECT_EQ(back->unpacked[0].item, 3);
  EXPECT_EQ(back->unpacked[0].quantity, 1);
  EXPECT_EQ(back->unpacked[0].reason, original.unpacked[0].reason);
  EXPECT_EQ(back->volume_lower_bound, 1);
  EXPECT_TRUE(back->top_down_buildable);
}

TEST(ParsePlan, RoundTripsRoundedSizes) {
  Order order = MustParse(R"({"bin": {"size": [1, 1, 1]},
      "items": [{"sku": "T", "size": [0.3333333333333333, 0.5, 0.25], "quantity": 2}]})");
  Solution s;
  s.bins.push_back(
      {{At(0, 0, {0, 0, 0}, {500, 334, 250}, 0), At(0, 1, {0, 334, 0}, {334, 500, 250}, 1)}});
  ValidationErrors errors;
  auto back =
      ParsePlan(order, json::parse(PlanToJson(order, s, Planner::kJampack, 0).dump()), &errors);
  ASSERT_TRUE(back) << errors.Summary();
  ExpectSamePlacement(back->bins[0].placements[0], s.bins[0].placements[0]);
  ExpectSamePlacement(back->bins[0].placements[1], s.bins[0].placements[1]);
}

class ParsePlanErrors : public testing::Test {
 protected:
  json Plan() {
    return json::parse(PlanToJson(order_, TwoItemSolution(), Planner::kJampack, 1).dump());
  }
  std::string Errors(const json& plan) {
    ValidationErrors errors;
    EXPECT_FALSE(ParsePlan(order_, plan, &errors));
    return errors.Summary();
  }
  Order order_ = TwoItemOrder();
};

TEST_F(ParsePlanErrors, Structure) {
  EXPECT_EQ(Errors(json::array()), "must be a JSON object");
  json plan = Plan();
  plan.erase("bins");
  plan.erase("stats");
  EXPECT_EQ(Errors(plan), "/bins: is required; /stats: is required");
  plan = Plan();
  plan["bins"] = 1;
  plan["unpacked"] = "none";
  EXPECT_EQ(Errors(plan), "/bins: must be an array; /unpacked: must be an array");
  plan = Plan();
  plan["stats"]["top_down_buildable"] = "yes";
  plan["stats"].erase("volume_lower_bound");
  EXPECT_EQ(
      Errors(plan),
      "/stats/volume_lower_bound: is required; /stats/top_down_buildable: must be true or false");
}

TEST_F(ParsePlanErrors, PlacementFields) {
  json plan = Plan();
  json& p = plan["bins"][0]["placements"][1];
  p.erase("support");
  p["unit"] = "one";
  p["position"] = {0, 0};
  p["sequence"] = 1.5;
  EXPECT_EQ(
      Errors(plan),
      "/bins/0/placements/1/support: is required; /bins/0/placements/1/unit: must be an integer; "
      "/bins/0/placements/1/sequence: must be an integer; "
      "/bins/0/placements/1/position: must be an array of 3 numbers");
}

TEST_F(ParsePlanErrors, PositionsMustLieOnTheTickGrid) {
  json plan = Plan();
  plan["bins"][0]["placements"][0]["position"] = {0.25, 0, 1e300};
  EXPECT_EQ(Errors(plan),
            "/bins/0/placements/0/position/0: must be a multiple of the order's tick (0.1 cm); "
            "/bins/0/placements/0/position/2: is too far from the origin");
}

TEST_F(ParsePlanErrors, Names) {
  json plan = Plan();
  plan["bins"][0]["placements"][0]["sku"] = "Z";
  plan["unpacked"][0]["sku"] = "Y";
  EXPECT_EQ(Errors(plan),
            "/bins/0/placements/0/sku: no item line of the order has this sku; "
            "/unpacked/0/sku: no item line of the order has this sku");
}

TEST_F(ParsePlanErrors, RepeatedSkuIsMatchedBySize) {
  json plan = Plan();
  plan["bins"][1]["placements"][0]["size"] = {5, 5, 5};
  plan["unpacked"].push_back({{"sku", "B"}, {"quantity", 1}});
  EXPECT_EQ(Errors(plan),
            "/bins/1/placements/0/size: matches none of the item lines with sku \"B\"; "
            "/unpacked/1/size: is required: several item lines have sku \"B\"");
}

TEST_F(ParsePlanErrors, OtherOrder) {
  json plan = Plan();
  plan["units"] = "mm";
  plan["order_id"] = "PO-8";
  plan["bins"][0]["size"] = {10, 10, 6};
  plan["bins"][1]["index"] = 0;
  EXPECT_EQ(Errors(plan),
            "/units: is \"mm\" but the order's units are \"cm\"; "
            "/order_id: is \"PO-8\" but the order's order_id is \"PO-7\"; "
            "/bins/0/size: does not match the order's bin size; "
            "/bins/1/index: must equal the bin's position in /bins (1)");
}

// Issue 8: the stability figures of a plan, written rounded and read back for the checker.
Solution StabilitySolution() {
  Solution s = TwoItemSolution();
  std::vector<Placement>& first = s.bins[0].placements;
  first[1].com_margin = 12.3456;  // ticks (0.1 cm = 1 mm): 12.35 mm
  first[1].load = 3.14159;
  first[2].com_margin = std::numeric_limits<double>::quiet_NaN();  // touches nothing below
  first[2].load = 0;
  first[0].com_margin = -4.2;  // outside the hull
  first[0].load = 1234.5678;
  s.bins[0].cog = {123.4, 56.6, 7};  // ticks
  s.stability_stats = {7, 0.0123456};
  return s;
}

TEST(PlanToJson, WritesStabilityFigures) {
  Order order = TwoItemOrder();
  json plan = PlanToJson(order, StabilitySolution(), Planner::kJampack, 1);
  const json& placements = plan["bins"][0]["placements"];  // in sequence order
  EXPECT_EQ(placements[0]["com_margin"], json(12.35));
  EXPECT_EQ(placements[0]["load"], json(3.142));
  EXPECT_EQ(placements[1]["com_margin"], json(nullptr));
  EXPECT_EQ(placements[1]["load"], 0);
  EXPECT_EQ(placements[2]["com_margin"], json(-4.2));
  EXPECT_EQ(placements[2]["load"], json(1234.568));
  EXPECT_EQ(plan["bins"][0]["cog"], json({12.3, 5.7, 0.7}));  // cm, on the tick grid
  EXPECT_EQ(plan["bins"][1]["cog"], json({0, 0, 0}));
  EXPECT_EQ(plan["stability"], json({{"level", "support"},
                                     {"com_margin", 5},
                                     {"friction", 0.5},
                                     {"lateral_g", 0},
                                     {"lp_solves", 7},
                                     {"lp_ms", 12.346}}));
}

TEST(PlanToJson, StabilityReportStatesTheOrdersOptions) {
  // 1 tick per inch: a com_margin of 5 mm is applied as 1 tick, 25.4 mm.
  Order order = MustParse(R"({"units": "in", "bin": {"size": [48, 40, 40]},
      "items": [{"sku": "A", "size": [10, 10, 10]}],
      "options": {"stability": "equilibrium", "com_margin": 5, "friction": 0.75,
                  "lateral_g": 0.25}})");
  ASSERT_EQ(order.ticks_per_unit, 1);
  Solution s;
  s.bins.push_back({{At(0, 0, {0, 0, 0}, {10, 10, 10}, 0)}});
  s.bins[0].placements[0].com_margin = 5;  // 5 inches = 127 mm
  s.bins[0].cog = {5, 5, 5};
  json plan = PlanToJson(order, s, Planner::kJampack, 1);
  EXPECT_EQ(plan["bins"][0]["placements"][0]["com_margin"], json(127));
  EXPECT_EQ(plan["bins"][0]["cog"], json({5, 5, 5}));
  EXPECT_EQ(plan["stability"]["level"], "equilibrium");
  EXPECT_EQ(plan["stability"]["com_margin"], json(25.4));
  EXPECT_EQ(plan["stability"]["friction"], json(0.75));
  EXPECT_EQ(plan["stability"]["lateral_g"], json(0.25));
}

TEST(ParsePlan, ReadsStabilityFiguresBack) {
  Order order = TwoItemOrder();
  json plan = json::parse(PlanToJson(order, StabilitySolution(), Planner::kJampack, 1).dump());
  ValidationErrors errors;
  std::optional<Solution> back = ParsePlan(order, plan, &errors);
  ASSERT_TRUE(back) << errors.Summary();
  const auto& placed = back->bins[0].placements;  // sequence order
  EXPECT_DOUBLE_EQ(placed[0].com_margin, 12.35);  // ticks
  EXPECT_DOUBLE_EQ(placed[0].load, 3.142);
  EXPECT_TRUE(std::isnan(placed[1].com_margin));  // null
  EXPECT_EQ(placed[1].load, 0);
  EXPECT_DOUBLE_EQ(placed[2].com_margin, -4.2);
  EXPECT_DOUBLE_EQ(placed[2].load, 1234.568);
  EXPECT_DOUBLE_EQ(back->bins[0].cog[0], 123);
  EXPECT_DOUBLE_EQ(back->bins[0].cog[1], 57);
  EXPECT_DOUBLE_EQ(back->bins[0].cog[2], 7);
  EXPECT_EQ(back->stability_stats.lp_solves, 7);
  EXPECT_DOUBLE_EQ(back->stability_stats.lp_seconds, 0.012346);
}

// What PlanToJson rounds away is within PlanTolerances, in every unit and on every grid, so
// VerifyPlan never fails a plan for its own rounding (and the tolerances are not looser than
// half a rounding step).
TEST(ParsePlan, RoundingStaysWithinPlanTolerances) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> fraction(0, 1);
  for (const char* units : {"mm", "cm", "m", "in"}) {
    for (const char* edge : {"1", "1.5", "1.25", "1.125"}) {  // 1, 10, 100, 1000 ticks per unit
      Order order = MustParse(std::string(R"({"units": ")") + units +
                              R"(", "bin": {"size": [1000, 800, 900]},
          "items": [{"sku": "A", "size": [)" +
                              edge + R"(, 1, 1]}]})");
      const CheckTolerances tol = PlanTolerances(order);
      const double tpu = order.ticks_per_unit;
      EXPECT_LE(tol.length_ticks, std::max(0.5, 0.005 * TicksPerMm(order)) * (1 + 1e-6) + 1e-5)
          << units << " " << edge;
      EXPECT_LE(tol.mass_kg, 0.0005 * (1 + 1e-6) + 1e-5);
      for (int trial = 0; trial < 200; ++trial) {
        Solution s;
        Placement p = At(0, 0, {0, 0, 0}, order.instance.items()[0].size, 0);
        p.com_margin = (fraction(rng) - 0.2) * 400 * tpu;
        p.load = fraction(rng) * 1e5;
        s.bins.push_back({{p}});
        for (int a = 0; a < 3; ++a) s.bins[0].cog[a] = fraction(rng) * 800 * tpu;
        json plan = json::parse(PlanToJson(order, s, Planner::kJampack, 0).dump());
        ValidationErrors errors;
        std::optional<Solution> back = ParsePlan(order, plan, &errors);
        ASSERT_TRUE(back) << errors.Summary();
        const Placement& q = back->bins[0].placements[0];
        EXPECT_LE(std::fabs(q.com_margin - p.com_margin), tol.length_ticks) << units << edge;
        EXPECT_LE(std::fabs(q.load - p.load), tol.mass_kg);
        for (int a = 0; a < 3; ++a) {
          EXPECT_LE(std::fabs(back->bins[0].cog[a] - s.bins[0].cog[a]), tol.length_ticks);
        }
      }
    }
  }
}

// Plans written before issue 8 state no load, com_margin, cog or stability: they read as "not
// declared" (NaN), which CheckPlan does not compare.
TEST(ParsePlan, ReadsPlansWithoutStabilityFigures) {
  Order order = TwoItemOrder();
  json plan = json::parse(PlanToJson(order, StabilitySolution(), Planner::kJampack, 1).dump());
  plan.erase("stability");
  for (json& bin : plan["bins"]) {
    bin.erase("cog");
    for (json& p : bin["placements"]) {
      p.erase("com_margin");
      p.erase("load");
    }
  }
  ValidationErrors errors;
  std::optional<Solution> back = ParsePlan(order, plan, &errors);
  ASSERT_TRUE(back) << errors.Summary();
  for (const PackedBin& bin : back->bins) {
    for (double c : bin.cog) EXPECT_TRUE(std::isnan(c));
    for (const Placement& p : bin.placements) {
      EXPECT_TRUE(std::isnan(p.com_margin));
      EXPECT_TRUE(std::isnan(p.load));
    }
  }
  EXPECT_EQ(back->stability_stats.lp_solves, 0);
  EXPECT_EQ(back->stability_stats.lp_seconds, 0);
  // Explicit nulls read the same way (a cog component too).
  plan["bins"][0]["placements"][0]["load"] = nullptr;
  plan["bins"][0]["cog"] = {1, nullptr, 2};
  back = ParsePlan(order, plan, &errors);
  ASSERT_TRUE(back) << errors.Summary();
  EXPECT_TRUE(std::isnan(back->bins[0].placements[0].load));
  EXPECT_DOUBLE_EQ(back->bins[0].cog[0], 10);
  EXPECT_TRUE(std::isnan(back->bins[0].cog[1]));
}

TEST_F(ParsePlanErrors, StabilityFigures) {
  json plan = Plan();
  plan["bins"][0]["placements"][0]["com_margin"] = "wide";
  plan["bins"][0]["placements"][1]["load"] = true;
  plan["bins"][0]["cog"] = {1, 2};
  plan["bins"][1]["cog"] = {1, "a", 3};
  EXPECT_EQ(Errors(plan),
            "/bins/0/cog: must be an array of 3 numbers (or nulls); "
            "/bins/0/placements/0/com_margin: must be a number or null; "
            "/bins/0/placements/1/load: must be a number or null; "
            "/bins/1/cog/1: must be a number or null");
}

TEST_F(ParsePlanErrors, StabilityReport) {
  json plan = Plan();
  plan["stability"] = "com";
  EXPECT_EQ(Errors(plan), "/stability: must be an object");
  plan = Plan();
  plan["stability"]["level"] = "com";
  plan["stability"]["lp_solves"] = -1;
  plan["stability"]["lp_ms"] = "fast";
  EXPECT_EQ(Errors(plan),
            "/stability/level: is \"com\" but the order asks for \"support\"; "
            "/stability/lp_solves: must be an integer >= 0; /stability/lp_ms: must be a number");
}

// README "Limits": a plan is at most kPlanBytesPerUnit per unit plus kPlanBytesFixed, compact
// (HTTP) or pretty (CLI). The worst case per unit: one unit per bin, skus of 128 characters
// that JSON escapes to 2 bytes each, numbers with every digit they can have.
constexpr std::size_t kPlanBytesPerUnit = 600;
constexpr std::size_t kPlanBytesFixed = 1024;

TEST(PlanToJson, SizeIsBoundedPerUnit) {
  const int lines = 1000;
  json doc = {{"order_id", std::string(256, '"')}, {"bin", {{"size", {1e6, 1e6, 1e6}}}}};
  for (int i = 0; i < lines; ++i) {
    std::string sku = std::string(125, '\\') + std::to_string(1000 + i).substr(1);
    doc["items"].push_back({{"sku", sku},
                            {"size", {999999.999, 999999.998, 999999.997}},
                            {"weight", 1.2345678901234567e300}});
  }
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(doc, &errors);
  ASSERT_TRUE(order) << errors.Summary();
  ASSERT_EQ(order->instance.items()[0].sku.size(), 128u);
  Solution s;
  for (int i = 0; i < lines; ++i) {
    if (i % 2) {
      s.unpacked.push_back({i, 1, "larger than the bin in every allowed rotation"});
      continue;
    }
    Placement p = At(i, 199999, {-123456789, -123456788, -123456787},
                     order->instance.items()[i].size, 199999, 0.12345678901234567);
    p.com_margin = -1073741823.4567;  // ticks, 2^30: mm with 2 decimals
    p.load = 1.2345678901234567e300;
    PackedBin bin{{p}};
    bin.cog = {-1073741823.4567, -1073741822.4567, -1073741821.4567};
    s.bins.push_back(bin);
  }
  const ordered_json plan = PlanToJson(*order, s, Planner::kJampack, 123456789.123);
  const std::size_t compact = plan.dump().size(), pretty = PrettyJson(plan).size();
  EXPECT_LE(compact, kPlanBytesPerUnit * lines + kPlanBytesFixed);
  EXPECT_LE(pretty, kPlanBytesPerUnit * lines + kPlanBytesFixed);
  std::cout << "worst-case plan bytes per unit: compact " << compact / lines << ", pretty "
            << pretty / lines << "\n";
}

TEST(ParsePlan, ReadsPlansThatStateExactSizes) {
  // Plans written before sizes were reported on the grid stated the item's size as given.
  Order order = MustParse(R"({"bin": {"size": [1.00059, 1, 1]},
      "items": [{"sku": "T", "size": [0.3333333333333333, 0.5, 0.25], "quantity": 2}]})");
  Solution s;
  s.bins.push_back(
      {{At(0, 0, {0, 0, 0}, {500, 334, 250}, 0), At(0, 1, {0, 334, 0}, {334, 500, 250}, 1)}});
  json plan = PlanToJson(order, s, Planner::kJampack, 0);
  plan["bins"][0]["size"] = {1.00059, 1, 1};
  plan["bins"][0]["placements"][0]["size"] = {0.5, 0.3333333333333333, 0.25};
  ValidationErrors errors;
  auto back = ParsePlan(order, plan, &errors);
  ASSERT_TRUE(back) << errors.Summary();
  ExpectSamePlacement(back->bins[0].placements[0], s.bins[0].placements[0]);
  ExpectSamePlacement(back->bins[0].placements[1], s.bins[0].placements[1]);
}

TEST_F(ParsePlanErrors, MessagesQuoteLittleOfTheirInput) {
  json plan = Plan();
  plan["order_id"] = std::string(1 << 20, 'x');
  EXPECT_EQ(Errors(plan), "/order_id: is \"" + std::string(64, 'x') +
                              "... (1048576 bytes)\" but the order's order_id is \"PO-7\"");
}

TEST(ParsePlan, LeavesSemanticViolationsToTheChecker) {
  Order order = TwoItemOrder();
  json plan = json::parse(PlanToJson(order, TwoItemSolution(), Planner::kJampack, 1).dump());
  // Overlapping, duplicated, out of the bin, wrong orientation (on the grid): all readable.
  json& placements = plan["bins"][0]["placements"];
  placements[1]["position"] = placements[0]["position"];
  placements[2]["unit"] = 7;
  placements[2]["position"] = {-3, 100, 0.5};
  placements[2]["size"] = {2, 4, 3};  // B is upright-only: lying down is for CheckPlan to refuse
  placements[0]["sku"] = "A";
  placements[0]["support"] = 0.1;
  plan["stats"]["top_down_buildable"] = false;
  ValidationErrors errors;
  std::optional<Solution> s = ParsePlan(order, plan, &errors);
  ASSERT_TRUE(s) << errors.Summary();
  const Placement& b = s->bins[0].placements[2];
  EXPECT_EQ(b.item, 1);
  EXPECT_EQ(b.unit, 7);
  EXPECT_EQ(b.position, (Point{-30, 1000, 5}));
  EXPECT_EQ(b.size, (Dims{20, 40, 30}));
  EXPECT_FALSE(s->top_down_buildable);
}

TEST(ParsePlan, SizesOffTheGridThatMatchNoOrientationAreRejected) {
  Order order = TwoItemOrder();
  json plan = json::parse(PlanToJson(order, TwoItemSolution(), Planner::kJampack, 1).dump());
  plan["bins"][0]["placements"][0]["size"] = {4, 4, 2.25};
  ValidationErrors errors;
  EXPECT_FALSE(ParsePlan(order, plan, &errors));
  EXPECT_EQ(errors.Summary(),
            "/bins/0/placements/0/size/2: must be a multiple of the order's tick (0.1 cm)");
}

}  // namespace
}  // namespace jp::api

namespace jp::api {
namespace {

// Issue 10: a plan of shaped items reports each placement's pose and reads back to a plan the
// checker passes (voxel overlap and support from the plan and the order alone).
TEST(PlanToJson, ShapedItemsReportTheirPoseAndVerify) {
  const Order order = MustParse(R"({"bin": {"size": [200, 150, 120]}, "items": [
      {"sku": "can", "quantity": 3, "shape": {"primitive": "cylinder", "radius": 25, "height": 50}},
      {"sku": "ring", "shape": {"primitive": "torus", "radius": 30, "tube": 10}},
      {"sku": "cube", "quantity": 2, "shape": {"mesh": {"format": "obj", "data": "diAwIDAgMAp2IDIwIDAgMAp2IDAgMjAgMAp2IDIwIDIwIDAKdiAwIDAgMjAKdiAyMCAwIDIwCnYgMCAyMCAyMAp2IDIwIDIwIDIwCmYgMSAzIDIKZiAyIDMgNApmIDUgNiA3CmYgNiA4IDcKZiAxIDIgNQpmIDIgNiA1CmYgMyA3IDQKZiA0IDcgOApmIDEgNSAzCmYgMyA1IDcKZiAyIDQgNgpmIDQgOCA2Cg=="}}},
      {"sku": "box", "size": [40, 30, 20]}],
      "options": {"stability": "com"}})");
  Params params;
  params.planner = order.planner;
  Result<Solution> solution = Optimize(order.instance, params);
  ASSERT_TRUE(solution.ok()) << solution.status().message();
  const json plan = json::parse(PlanToJson(order, *solution, order.planner, 1).dump());
  EXPECT_EQ(plan["planner"], "heightmap");
  int with_pose = 0;
  for (const json& p : plan["bins"][0]["placements"]) {
    if (p["sku"] == "box") {
      EXPECT_FALSE(p.contains("pose"));
      continue;
    }
    ++with_pose;
    EXPECT_TRUE(p["pose"].is_number_integer());
    ASSERT_TRUE(p["rotation"].is_array());
    EXPECT_EQ(p["rotation"].size(), 9u);
    EXPECT_GT(p["voxels"].get<int>(), 0);
  }
  EXPECT_EQ(with_pose, 6);
  // Still one placement per line for people (json_print.h).
  const std::string pretty = PrettyJson(PlanToJson(order, *solution, order.planner, 1));
  EXPECT_NE(pretty.find("\"pose\": 0, \"rotation\": ["), std::string::npos);
  const PlanVerification verdict = VerifyPlan(order, plan);
  EXPECT_TRUE(verdict.valid()) << verdict.errors.Summary()
                               << (verdict.report.ok() ? "" : verdict.report.violations[0]);
  // A pose index the model does not have is the checker's finding, at that placement.
  json bad = plan;
  for (json& p : bad["bins"][0]["placements"]) {
    if (p.contains("pose")) {
      p["pose"] = 999;
      break;
    }
  }
  const PlanVerification rejected = VerifyPlan(order, bad);
  ASSERT_TRUE(rejected.solution);
  EXPECT_FALSE(rejected.report.ok());
}

}  // namespace
}  // namespace jp::api
