#include "service/cli/cli_pack.h"

#include <algorithm>
#include <iostream>
#include <thread>
#include <utility>

#include <nlohmann/json.hpp>

#include "api/order_json.h"
#include "api/pack_order.h"
#include "api/vmac_xml.h"
#include "core/planners/registry.h"
#include "service/cli/cli_common.h"

namespace jp::cli {

namespace {

constexpr const char* kUsage =
    "usage: jampacker pack ORDER [--planner P] [--format F] [-o PLAN] [--output-format F]\n"
    "\n"
    "Packs the order (a file, or - for standard input) and writes the plan as JSON to standard\n"
    "output or to PLAN. The plan is verified by the independent checker first; a plan that\n"
    "fails it is never written. ORDER is a JSON order or a VMAC order.xml (recognised by its\n"
    "first character, '<').\n"
    "\n"
    "  --planner P        jampack (default), ep-ffd, layered or auto (docs/planners.md); "
    "overrides\n"
    "                     the order's \"planner\"\n"
    "  --format F         the order's format: json or vmac (default: by content)\n"
    "  -o, --output       where to write the plan (default: standard output)\n"
    "  --output-format F  json (the plan) or vmac (a VMAC packlist.xml); default: vmac when\n"
    "                     PLAN ends in .xml, else json\n"
    "\n"
    "Exit codes: 0 plan written, 2 bad arguments or invalid order, 1 internal failure.\n";

}  // namespace

int RunPack(const std::vector<std::string>& args) {
  Result<Arguments> parsed =
      ParseArguments(args, {"--planner", "-o", "--output", "--format", "--output-format"});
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

  bool vmac_in = false, vmac_out = output.size() > 4 && output.ends_with(".xml");
  for (auto [name, vmac] : {std::pair{"--format", &vmac_in}, {"--output-format", &vmac_out}}) {
    auto it = parsed->values.find(name);
    if (it == parsed->values.end()) continue;
    if (it->second != "json" && it->second != "vmac") {
      return UsageError(std::string(name) + ": must be json or vmac", kUsage);
    }
    *vmac = it->second == "vmac";
  }

  std::optional<Planner> planner_flag;
  if (auto it = parsed->values.find("--planner"); it != parsed->values.end()) {
    planner_flag = api::ParsePlanner(it->second);
    if (!planner_flag) {
      return UsageError("--planner: must be one of " + PlannerNames(), kUsage);
    }
  }

  const std::string& order_path = parsed->positional[0];
  Result<std::string> raw_order = ReadInput(order_path);
  if (!raw_order.ok()) {
    std::cerr << "error: " << raw_order.status().message() << "\n";
    return kExitBadInput;
  }
  std::optional<std::string> order_text =
      OrderJsonText(*raw_order, DisplayName(order_path), vmac_in);
  if (!order_text) return kExitBadInput;
  api::PackOptions options;
  options.planner = planner_flag;
  options.pretty = true;
  options.quality = Quality::kBalanced;  // a person at a terminal waits a second for fewer bins
  options.threads = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 2u));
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
  std::string text = *plan;
  if (vmac_out) {
    // The checked plan's own text, read back: the pack list states what the checker passed.
    api::ValidationErrors errors;
    std::optional<api::Order> order = api::ParseOrder(*order_text, &errors);
    std::optional<Solution> solution;
    if (order) solution = api::ParsePlan(*order, nlohmann::json::parse(text), &errors);
    if (!solution) {
      std::cerr << "error: internal: the plan does not read back: " << errors.Summary() << "\n";
      return kExitFailure;
    }
    text = api::VmacPackList(*order, *solution);
  }
  if (Status s = WriteOutput(output, text); !s.ok()) {
    std::cerr << "error: " << s.message() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace jp::cli
