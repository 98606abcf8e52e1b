#include "service/cli/cli_pack.h"

#include <iostream>

#include "api/order_json.h"
#include "api/pack_order.h"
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

  const std::string& order_path = parsed->positional[0];
  Result<std::string> order_text = ReadInput(order_path);
  if (!order_text.ok()) {
    std::cerr << "error: " << order_text.status().message() << "\n";
    return kExitBadInput;
  }
  api::PackOptions options;
  options.planner = planner_flag;
  options.pretty = true;
  api::ValidationErrors order_errors;
  Result<std::string> plan = api::PackOrder(*order_text, options, &order_errors);
  if (!plan.ok()) {
    if (!order_errors.errors.empty()) {
      PrintErrors(DisplayName(order_path), order_errors);
      return kExitBadInput;
    }
    const StatusCode code = plan.status().code();
    if (code == StatusCode::kInternal) {
      std::cerr << "error: internal: refusing to write the plan: " << plan.status().message()
                << "\n";
      return kExitFailure;
    }
    const bool caller_fault =
        code == StatusCode::kInvalidArgument || code == StatusCode::kResourceExhausted;
    std::cerr << "error: " << DisplayName(order_path)
              << ": packing failed: " << plan.status().ToString() << "\n";
    return caller_fault ? kExitBadInput : kExitFailure;
  }
  const std::string& text = *plan;
  if (Status s = WriteOutput(output, text); !s.ok()) {
    std::cerr << "error: " << s.message() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace jp::cli
