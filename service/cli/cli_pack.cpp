#include "service/cli/cli_pack.h"

#include <chrono>
#include <iostream>

#include <nlohmann/json.hpp>

#include "api/json_print.h"
#include "api/order_json.h"
#include "api/plan_verify.h"
#include "core/optimize.h"
#include "core/planners/registry.h"
#include "service/cli/cli_common.h"

namespace jp::cli {

namespace {

constexpr const char* kUsage =
    "usage: jampacker pack ORDER.json [--planner P] [-o PLAN.json]\n"
    "\n"
    "Packs the order (a file, or - for standard input) and writes the plan as JSON to standard\n"
    "output or to PLAN.json. The plan is verified by the independent checker first; a plan that\n"
    "fails it is never written.\n"
    "\n"
    "  --planner P   jampack (default), ep-ffd or auto (docs/planners.md); overrides the order's\n"
    "                \"planner\"\n"
    "  -o, --output  where to write the plan (default: standard output)\n"
    "\n"
    "Exit codes: 0 plan written, 2 bad arguments or invalid order, 1 internal failure.\n";

// Re-reads the written text and checks that, so nothing lost in serialising can slip through.
bool VerifyWrittenPlan(const api::Order& order, const std::string& text) {
  api::PlanVerification v = api::VerifyPlan(order, nlohmann::json::parse(text));
  if (v.valid()) return true;
  if (!v.solution) {
    std::cerr << "error: internal: the plan does not read back: " << v.errors.Summary() << "\n";
    return false;
  }
  std::cerr << "error: internal: refusing to write a plan that fails the checker:\n";
  for (const std::string& violation : v.report.violations) std::cerr << "  " << violation << "\n";
  return false;
}

}  // namespace

int RunPack(const std::vector<std::string>& args) {
  Result<Arguments> parsed = ParseArguments(args, {"--planner", "-o", "--output"});
  if (!parsed.ok()) return UsageError("pack: " + parsed.status().message(), kUsage);
  if (parsed->help) {
    std::cout << kUsage;
    return kExitOk;
  }
  if (parsed->positional.size() != 1) return UsageError("pack: expected one ORDER.json", kUsage);
  std::string output = "-";
  for (const char* name : {"-o", "--output"}) {
    if (auto it = parsed->values.find(name); it != parsed->values.end()) output = it->second;
  }

  std::optional<Planner> planner_flag;
  if (auto it = parsed->values.find("--planner"); it != parsed->values.end()) {
    planner_flag = api::ParsePlanner(it->second);
    if (!planner_flag) {
      return UsageError("--planner: must be one of " + PlannerNames(), kUsage);
    }
  }

  std::optional<api::Order> order = LoadOrder(parsed->positional[0]);
  if (!order) return kExitBadInput;
  Params params;
  params.planner = planner_flag.value_or(order->planner);

  const auto start = std::chrono::steady_clock::now();
  Result<Solution> solution = Optimize(order->instance, params);
  const double elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!solution.ok()) {
    const bool caller_fault = solution.status().code() == StatusCode::kInvalidArgument ||
                              solution.status().code() == StatusCode::kResourceExhausted;
    std::cerr << "error: " << DisplayName(parsed->positional[0]) << ": packing failed: "
              << solution.status().ToString() << "\n";
    return caller_fault ? kExitBadInput : kExitFailure;
  }

  const std::string text =
      api::PrettyJson(api::PlanToJson(*order, *solution, params.planner, elapsed_ms)) + "\n";
  if (!VerifyWrittenPlan(*order, text)) return kExitFailure;
  if (Status s = WriteOutput(output, text); !s.ok()) {
    std::cerr << "error: " << s.message() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace jp::cli
