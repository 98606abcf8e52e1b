// Plans are self-consistent in their own numbers (issue 6a): for sizes with more decimals than
// the tick grid, a plan reports the sizes the planner used (rounded up), so that a box at
// z = 30.623 rests on a box whose stated top is 30.623, not 30.62259. Checked by an independent
// exact reading of the plan text (exact_plan_check.h) and by VerifyPlan (what `check` runs).
#include <cstdint>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/order_json.h"
#include "api/plan_verify.h"
#include "core/optimize.h"
#include "tests/api/exact_plan_check.h"

namespace jp::api {
namespace {

using nlohmann::json;

TEST(PlanGeometry, RandomFiveDecimalOrdersAreSelfConsistent) {
  int stacked = 0;  // placements off the floor: the test must exercise support
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const json order_doc = testing_exact::RandomFiveDecimalOrder(seed);
    ValidationErrors errors;
    std::optional<Order> order = ParseOrder(order_doc, &errors);
    ASSERT_TRUE(order) << errors.Summary();
    ASSERT_EQ(order->ticks_per_unit, 1000);
    for (Planner planner : {Planner::kJampack, Planner::kEpFfd}) {
      Params params;
      params.planner = planner;
      Result<Solution> solution = Optimize(order->instance, params);
      ASSERT_TRUE(solution.ok()) << solution.status().ToString();
      // Through text, as every reader gets it.
      const json plan = json::parse(PlanToJson(*order, *solution, planner, 1).dump());
      std::vector<std::string> problems = testing_exact::ExactPlanCheck::Run(order_doc, plan);
      EXPECT_TRUE(problems.empty())
          << PlannerName(planner) << ": " << testing::PrintToString(problems) << "\n"
          << plan.dump().substr(0, 2000);
      PlanVerification v = VerifyPlan(*order, plan);
      EXPECT_TRUE(v.valid()) << v.errors.Summary() << testing::PrintToString(v.report.violations);
      for (const json& bin : plan["bins"]) {
        for (const json& p : bin["placements"]) stacked += p["position"][2] != 0;
      }
    }
  }
  EXPECT_GT(stacked, 300);
}

TEST(PlanGeometry, ExactCheckSeesAFloatingBox) {
  // The check itself must be able to fail: the plan of the issue, a box on a box whose
  // stated top is 0.00041 lower than its own bottom.
  const json order = json::parse(R"({"bin": {"size": [100, 100, 100]},
      "items": [{"sku": "A", "size": [10, 10, 30.62259], "quantity": 2}],
      "options": {"min_support": 0}})");
  json plan = json::parse(R"({"bins": [{"size": [100, 100, 100], "placements": [
      {"sku": "A", "position": [0, 0, 0], "size": [10, 10, 30.62259], "support": 1},
      {"sku": "A", "position": [0, 0, 30.623], "size": [10, 10, 30.62259], "support": 1}]}],
      "unpacked": []})");
  std::vector<std::string> problems = testing_exact::ExactPlanCheck::Run(order, plan);
  ASSERT_EQ(problems.size(), 1u) << testing::PrintToString(problems);
  EXPECT_NE(problems[0].find("/bins/0/placements/1: claims support 1"), std::string::npos)
      << problems[0];
  plan["bins"][0]["placements"][0]["size"][2] = 30.623;
  plan["bins"][0]["placements"][1]["size"][2] = 30.623;
  EXPECT_TRUE(testing_exact::ExactPlanCheck::Run(order, plan).empty());
  plan["bins"][0]["placements"][1]["position"][2] = 30;
  EXPECT_FALSE(testing_exact::ExactPlanCheck::Run(order, plan).empty());  // overlap
}

}  // namespace
}  // namespace jp::api
