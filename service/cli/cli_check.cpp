#include "service/cli/cli_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "api/check_pointers.h"
#include "api/json_text.h"
#include "api/order_json.h"
#include "api/plan_verify.h"
#include "api/simulation_json.h"
#include "service/cli/cli_common.h"

namespace jp::cli {

namespace {

constexpr const char* kUsage =
    "usage: jampacker check ORDER.json PLAN.json [--simulate [--shake-g G]]\n"
    "\n"
    "Verifies that PLAN.json is a valid plan for ORDER.json (either may be - for standard\n"
    "input): every unit placed once or listed as unpacked, inside the bin, in an allowed\n"
    "rotation, without overlap, within max_weight, with the declared support >= min_support,\n"
    "and a placement sequence a robot can build from above.\n"
    "\n"
    "PLAN.json is a plan (as `jampacker pack` writes it) or a job document (the body of\n"
    "GET /v1/jobs/{id}), whose \"result\" is checked; standard error says which was read.\n"
    "\n"
    "  --simulate    then drop each bin's units, in sequence order, into a rigid-body simulation\n"
    "                (Bullet Physics), let them settle, shake the load horizontally (+x, -x,\n"
    "                +y, -y), and list the units that moved more than 10 mm or 5 degrees\n"
    "  --shake-g G   the shake's acceleration in g, in [0, 1] (default 0.2; 0: settle only)\n"
    "\n"
    "Exit codes: 0 valid (and, with --simulate, no unit moved), 3 invalid (one line per\n"
    "violation on standard output, each starting with the JSON pointer of the offending part of\n"
    "PLAN.json), 1 with --simulate: valid but some unit moved (listed on standard output), or an\n"
    "internal failure, 2 bad arguments, unreadable order/plan or a job without a plan.\n";

constexpr int kExitUnitsMoved = 1;
constexpr double kMaxShakeG = 1.0;

// "1 bin", "2 bins".
std::string Count(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

// Where the plan sits in the document given: the document itself, or a job's "result".
struct PlanSource {
  const nlohmann::json* plan = nullptr;  // nullptr: the document holds no plan (error printed)
  std::string base;                      // JSON pointer of `plan` in the document
};

// A job document (GET /v1/jobs/{id}) is an object with "id" and "status" and no "bins"; anything
// else is taken as a plan, so that a broken plan is still reported field by field.
PlanSource FindPlan(const nlohmann::json& doc, const std::string& source) {
  const bool job = doc.is_object() && !doc.contains("bins") && doc.contains("id") &&
                   doc.contains("status") && doc["status"].is_string();
  if (!job) {
    std::cerr << "check: read " << source << " as a plan\n";
    return {&doc, ""};
  }
  const std::string status = doc["status"].get<std::string>();
  const std::string id = doc["id"].is_string() ? doc["id"].get<std::string>() : "?";
  if (status != "succeeded") {
    std::cerr << "error: " << source << ": a job document (job " << id << ") with status \""
              << status << "\", which has no plan to check";
    if (doc.contains("error") && doc["error"].is_string()) {
      std::cerr << " (error: " << doc["error"].get<std::string>() << ")";
    }
    std::cerr << "\n";
    return {};
  }
  auto result = doc.find("result");
  if (result == doc.end() || !result->is_object()) {
    std::cerr << "error: " << source << ": /result: a succeeded job document (job " << id
              << ") without its plan; job listings omit it, GET /v1/jobs/" << id << " has it\n";
    return {};
  }
  std::cerr << "check: read the plan from the job document's /result (job " << id << ")\n";
  return {&*result, "/result"};
}

// Field errors of the plan, with pointers into the document given.
api::ValidationErrors Rebased(api::ValidationErrors errors, const std::string& base) {
  for (api::FieldError& e : errors.errors) e.pointer = base + e.pointer;
  return errors;
}

// "12.3 mm, 4.5 deg"
std::string Figures(const sim::Motion& m) {
  char text[64];
  std::snprintf(text, sizeof text, "%.1f mm, %.1f deg", m.displacement_mm, m.rotation_deg);
  return text;
}

sim::Motion Largest(const std::vector<sim::Motion>& motions) {
  sim::Motion out;
  for (const sim::Motion& m : motions) {
    out.displacement_mm = std::max(out.displacement_mm, m.displacement_mm);
    out.rotation_deg = std::max(out.rotation_deg, m.rotation_deg);
  }
  return out;
}

// The physics verdict of a valid plan: a summary per bin, then one line per unit that moved.
int RunSimulation(const api::Order& order, const Solution& solution, double shake_g) {
  sim::Settings settings;
  settings.shake_g = shake_g;
  Result<std::vector<api::BinSimulation>> bins = api::SimulateBins(order, solution, settings);
  if (!bins.ok()) {
    std::cerr << "error: simulate: " << bins.status().message() << "\n";
    return kExitBadInput;
  }
  std::vector<std::string> moved;
  for (std::size_t b = 0; b < bins->size(); ++b) {
    const api::BinSimulation& bin = (*bins)[b];
    const sim::Report& r = bin.report;
    std::cout << "simulation: bin " << b << ": " << Count(r.settle.size(), "unit")
              << "; settle: " << r.moved_settle.size() << " moved (max "
              << Figures(Largest(r.settle)) << ")";
    if (shake_g > 0) {
      std::cout << "; shake " << shake_g << " g: " << r.moved_shake.size() << " moved (max "
                << Figures(Largest(r.shake)) << ")";
    }
    std::cout << "\n";
    for (std::size_t i = 0; i < r.settle.size(); ++i) {
      const bool settle = std::count(r.moved_settle.begin(), r.moved_settle.end(), int(i)) > 0;
      const bool shake = std::count(r.moved_shake.begin(), r.moved_shake.end(), int(i)) > 0;
      if (!settle && !shake) continue;
      std::string line =
          "moved: bin " + std::to_string(b) + " sequence " + std::to_string(bin.sequence[i]) +
          " sku " + order.instance.items()[bin.item[i]].sku + ": settle " + Figures(r.settle[i]);
      if (shake_g > 0) line += ", shake " + Figures(r.shake[i]);
      moved.push_back(line);
    }
  }
  for (const std::string& line : moved) std::cout << line << "\n";
  if (!moved.empty()) {
    std::cerr << "check: " << Count(moved.size(), "unit") << " moved in the simulation\n";
    return kExitUnitsMoved;
  }
  return kExitOk;
}

}  // namespace

int RunCheck(const std::vector<std::string>& args) {
  Result<Arguments> parsed = ParseArguments(args, {"--shake-g"}, {"--simulate"});
  if (!parsed.ok()) return UsageError("check: " + parsed.status().message(), kUsage);
  if (parsed->help) {
    std::cout << kUsage;
    return kExitOk;
  }
  const bool simulate = parsed->flags.count("--simulate") > 0;
  double shake_g = sim::Settings{}.shake_g;
  if (auto it = parsed->values.find("--shake-g"); it != parsed->values.end()) {
    if (!simulate) return UsageError("check: --shake-g needs --simulate", kUsage);
    const std::string& text = it->second;
    char* end = nullptr;
    const double value = text.empty() ? NAN : std::strtod(text.c_str(), &end);
    if (!std::isfinite(value) || end != text.c_str() + text.size() || value < 0 ||
        value > kMaxShakeG) {
      return UsageError("check: --shake-g: must be a number in [0, 1], got '" + text + "'", kUsage);
    }
    shake_g = value;
  }
  if (parsed->positional.size() != 2) {
    return UsageError("check: expected ORDER.json and PLAN.json", kUsage);
  }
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
  const std::string source = DisplayName(plan_path);
  api::ValidationErrors errors;
  std::optional<nlohmann::json> document =
      api::ParseJsonText(*text, api::OrderLimits{}.max_depth, &errors);
  if (!document) {
    PrintErrors(source, errors);
    return kExitBadInput;
  }
  const PlanSource plan = FindPlan(*document, source);
  if (!plan.plan) return kExitBadInput;
  api::PlanVerification v = api::VerifyPlan(*order, *plan.plan);
  if (!v.solution) {
    PrintErrors(source, Rebased(v.errors, plan.base));
    return kExitBadInput;
  }
  if (!v.report.ok()) {
    for (const Violation& violation : v.report.found) {
      std::cout << api::ViolationText(violation, plan.base) << "\n";
    }
    std::cerr << "error: " << source << ": plan is invalid ("
              << Count(v.report.found.size(), "violation") << " reported"
              << (v.report.capped ? "; there are more" : "") << ")\n";
    return kExitPlanInvalid;
  }
  std::size_t placements = 0;
  for (const PackedBin& bin : v.solution->bins) placements += bin.placements.size();
  std::cout << "plan is valid: " << Count(v.solution->bins.size(), "bin") << ", "
            << Count(placements, "placement") << "\n";
  if (simulate) return RunSimulation(*order, *v.solution, shake_g);
  return kExitOk;
}

}  // namespace jp::cli
