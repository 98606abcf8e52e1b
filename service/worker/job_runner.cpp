#include "service/worker/job_runner.h"

#include <exception>

#include <nlohmann/json.hpp>

#include "api/order_json.h"
#include "core/check/checker.h"
#include "core/optimize.h"

namespace jp::service {

namespace {

std::string Violations(const CheckReport& report) {
  constexpr std::size_t kShown = 3;
  std::string out;
  for (std::size_t i = 0; i < report.violations.size() && i < kShown; ++i) {
    if (i) out += "; ";
    out += report.violations[i];
  }
  if (report.violations.size() > kShown) {
    out += "; and " + std::to_string(report.violations.size() - kShown) + " more";
  }
  return out;
}

}  // namespace

Result<std::string> RunJob(const std::string& order_json, const RunOptions& options,
                           const ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  api::OrderLimits limits;
  if (options.max_units > 0) limits.max_units = options.max_units;
  api::ValidationErrors errors;
  std::optional<api::Order> order = api::ParseOrder(order_json, &errors, limits);
  if (!order) return Status::InvalidArgument("invalid order: " + errors.Summary());

  Params params;
  params.planner = order->planner;
  params.time_budget = options.time_budget;
  params.progress = progress;
  Result<Solution> solution = Optimize(order->instance, params);
  if (!solution.ok()) {
    if (solution.status().code() == StatusCode::kCancelled) return Status::Cancelled("canceled");
    return solution.status();
  }
  CheckReport report = CheckPlan(order->instance, *solution);
  if (!report.ok()) {
    const std::size_t n = report.violations.size();
    return Status::Internal("the plan failed the independent checker (" + std::to_string(n) +
                            (n == 1 ? " violation): " : " violations): ") + Violations(report));
  }
  const double elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  try {
    return api::PlanToJson(*order, *solution, order->planner, elapsed_ms).dump();
  } catch (const std::exception& e) {  // nlohmann throws on text it cannot encode
    return Status::Internal(std::string("could not write the plan JSON: ") + e.what());
  }
}

}  // namespace jp::service
