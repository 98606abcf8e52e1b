#include "api/plan_verify.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/stability/mass.h"
#include "core/stability/stability_model.h"

namespace jp::api {
namespace {

using nlohmann::json;

// Table II of the paper, with Jampack's plan: (0,0,0), (0,4,0), (4,0,4), the third resting on half
// of its base.
Order TableTwo() {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(R"({"bin": {"size": [10, 10, 10]},
      "items": [{"sku": "red", "size": [4, 4, 8], "rotation": "none"},
                {"sku": "blue", "size": [8, 4, 4], "rotation": "none"},
                {"sku": "third", "size": [4, 8, 4], "rotation": "none"}],
      "options": {"min_support": 0, "keep_order": true}})",
                                          &errors);
  EXPECT_TRUE(order) << errors.Summary();
  return *order;
}

Solution TableTwoPlan() {
  Solution s;
  PackedBin bin;
  bin.placements = {{0, 0, {0, 0, 0}, {4, 4, 8}, 0, 1.0},
                    {1, 0, {0, 4, 0}, {8, 4, 4}, 1, 1.0},
                    {2, 0, {4, 0, 4}, {4, 8, 4}, 2, 0.5}};
  // The figures a plan declares (load, com_margin, cog), as Optimize sets them.
  SetLoadPathFigures(TableTwo().instance, StabilityMasses(TableTwo().instance), bin);
  s.bins.push_back(bin);
  s.volume_lower_bound = 1;
  return s;
}

TEST(VerifyPlan, AcceptsAValidPlan) {
  Order order = TableTwo();
  PlanVerification v = VerifyPlan(order, PlanToJson(order, TableTwoPlan(), Planner::kJampack, 1));
  EXPECT_TRUE(v.valid()) << v.errors.Summary() << testing::PrintToString(v.report.violations);
}

TEST(VerifyPlan, ReportsCheckerViolations) {
  Order order = TableTwo();
  Solution bad = TableTwoPlan();
  bad.bins[0].placements[2].position = {0, 0, 4};  // into the red box
  PlanVerification v = VerifyPlan(order, PlanToJson(order, bad, Planner::kJampack, 1));
  ASSERT_TRUE(v.solution) << v.errors.Summary();
  EXPECT_FALSE(v.valid());
  EXPECT_FALSE(v.report.ok());
}

// A plan on a pallet with overhang 1 per side states negative positions; ParsePlan reads them
// and the checker measures support over the deck only.
TEST(VerifyPlan, ReadsAnOverhangingPlan) {
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(R"({"bin": {"size": [10, 10, 10], "overhang": [1, 1]},
      "items": [{"sku": "red", "size": [4, 4, 8], "rotation": "none"}],
      "options": {"min_support": 0.5}})",
                                          &errors);
  ASSERT_TRUE(order) << errors.Summary();
  Solution s;
  PackedBin bin;
  bin.placements = {{0, 0, {-1, -1, 0}, {4, 4, 8}, 0, 9.0 / 16}};
  SetLoadPathFigures(order->instance, StabilityMasses(order->instance), bin);
  s.bins.push_back(bin);
  s.volume_lower_bound = 1;
  json plan = PlanToJson(*order, s, Planner::kJampack, 1);
  EXPECT_EQ(plan["bins"][0]["placements"][0]["position"], json::parse("[-1, -1, 0]"));
  PlanVerification v = VerifyPlan(*order, plan);
  EXPECT_TRUE(v.valid()) << v.errors.Summary() << testing::PrintToString(v.report.violations);
  plan["bins"][0]["placements"][0]["position"] = {-2, -1, 0};  // beyond the allowance
  v = VerifyPlan(*order, plan);
  ASSERT_TRUE(v.solution) << v.errors.Summary();
  EXPECT_FALSE(v.report.ok());
}

TEST(VerifyPlan, ReportsUnreadablePlans) {
  Order order = TableTwo();
  PlanVerification v = VerifyPlan(order, json::object());
  EXPECT_FALSE(v.solution);
  EXPECT_FALSE(v.valid());
  EXPECT_EQ(v.errors.Summary(), "/bins: is required; /unpacked: is required; /stats: is required");
}

}  // namespace
}  // namespace jp::api
