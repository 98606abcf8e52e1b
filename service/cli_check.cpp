#include "service/cli_check.h"

#include <iostream>

#include <nlohmann/json.hpp>

#include "api/json_text.h"
#include "api/order_json.h"
#include "api/plan_verify.h"
#include "service/cli_common.h"

namespace jp::cli {

namespace {

constexpr const char* kUsage =
    "usage: jampacker check ORDER.json PLAN.json\n"
    "\n"
    "Verifies that PLAN.json is a valid plan for ORDER.json (either may be - for standard input):\n"
    "every unit placed once or listed as unpacked, inside the bin, in an allowed rotation, without\n"
    "overlap, within max_weight, with the declared support >= min_support, and a placement\n"
    "sequence a robot can build from above.\n"
    "\n"
    "Exit codes: 0 valid, 3 invalid (one line per violation on standard output),\n"
    "2 bad arguments or unreadable order/plan, 1 internal failure.\n";

}  // namespace

int RunCheck(const std::vector<std::string>& args) {
  Result<Arguments> parsed = ParseArguments(args, {});
  if (!parsed.ok()) return UsageError("check: " + parsed.status().message(), kUsage);
  if (parsed->help) {
    std::cout << kUsage;
    return kExitOk;
  }
  if (parsed->positional.size() != 2) return UsageError("check: expected ORDER.json and PLAN.json", kUsage);
  const std::string& order_path = parsed->positional[0];
  const std::string& plan_path = parsed->positional[1];
  if (order_path == "-" && plan_path == "-") {
    return UsageError("check: only one of ORDER.json and PLAN.json can be standard input", kUsage);
  }

  std::optional<api::Order> order = LoadOrder(order_path);
  if (!order) return kExitBadInput;
  Result<std::string> text = ReadInput(plan_path);
  if (!text.ok()) {
    std::cerr << "error: " << text.status().message() << "\n";
    return kExitBadInput;
  }
  api::ValidationErrors errors;
  std::optional<nlohmann::json> document = api::ParseJsonText(*text, api::OrderLimits{}.max_depth, &errors);
  if (!document) {
    PrintErrors(DisplayName(plan_path), errors);
    return kExitBadInput;
  }
  api::PlanVerification v = api::VerifyPlan(*order, *document);
  if (!v.solution) {
    PrintErrors(DisplayName(plan_path), v.errors);
    return kExitBadInput;
  }
  if (!v.report.ok()) {
    for (const std::string& violation : v.report.violations) std::cout << violation << "\n";
    std::cerr << "error: " << DisplayName(plan_path) << ": plan is invalid ("
              << v.report.violations.size() << " violations reported)\n";
    return kExitPlanInvalid;
  }
  std::size_t placements = 0;
  for (const PackedBin& bin : v.solution->bins) placements += bin.placements.size();
  std::cout << "plan is valid: " << v.solution->bins.size() << " bins, " << placements << " placements\n";
  return kExitOk;
}

}  // namespace jp::cli
