#include "service/cli/cli_check.h"

#include <iostream>

#include <nlohmann/json.hpp>

#include "api/check_pointers.h"
#include "api/json_text.h"
#include "api/order_json.h"
#include "api/plan_verify.h"
#include "service/cli/cli_common.h"

namespace jp::cli {

namespace {

constexpr const char* kUsage =
    "usage: jampacker check ORDER.json PLAN.json\n"
    "\n"
    "Verifies that PLAN.json is a valid plan for ORDER.json (either may be - for standard\n"
    "input): every unit placed once or listed as unpacked, inside the bin, in an allowed\n"
    "rotation, without overlap, within max_weight, with the declared support >= min_support,\n"
    "and a placement sequence a robot can build from above.\n"
    "\n"
    "PLAN.json is a plan (as `jampacker pack` writes it) or a job document (the body of\n"
    "GET /v1/jobs/{id}), whose \"result\" is checked; standard error says which was read.\n"
    "\n"
    "Exit codes: 0 valid, 3 invalid (one line per violation on standard output, each starting\n"
    "with the JSON pointer of the offending part of PLAN.json), 2 bad arguments, unreadable\n"
    "order/plan or a job without a plan, 1 internal failure.\n";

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

}  // namespace

int RunCheck(const std::vector<std::string>& args) {
  Result<Arguments> parsed = ParseArguments(args, {});
  if (!parsed.ok()) return UsageError("check: " + parsed.status().message(), kUsage);
  if (parsed->help) {
    std::cout << kUsage;
    return kExitOk;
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
  return kExitOk;
}

}  // namespace jp::cli
