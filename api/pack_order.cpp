#include "api/pack_order.h"

#include <exception>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/cell_reach.h"
#include "api/check_pointers.h"
#include "api/json_print.h"
#include "api/plan_verify.h"
#include "api/simulation_json.h"
#include "core/optimize.h"
#include "executor/cell/reference_cells.h"

namespace jp::api {

namespace {

// The first few violations, so a job's error stays one readable line.
std::string Violations(const std::vector<Violation>& found, bool capped) {
  constexpr std::size_t kShown = 3;
  std::string out;
  for (std::size_t i = 0; i < found.size() && i < kShown; ++i) {
    if (i) out += "; ";
    out += ViolationText(found[i]);
  }
  if (found.size() > kShown) out += "; and " + std::to_string(found.size() - kShown) + " more";
  if (capped) out += "; and more not counted";
  return out;
}

}  // namespace

Result<std::string> PackOrder(std::string_view order_text, const PackOptions& options,
                              ValidationErrors* order_errors) {
  const auto start = std::chrono::steady_clock::now();
  ValidationErrors errors;
  std::optional<Order> order = ParseOrder(order_text, &errors, options.limits);
  if (!order) {
    Status invalid = Status::InvalidArgument("invalid order: " + errors.Summary());
    if (order_errors) *order_errors = std::move(errors);
    return invalid;
  }

  Params params;
  params.planner = options.planner.value_or(order->planner);
  params.time_budget = options.time_budget;
  params.layered = order->layered;
  params.heightmap = order->heightmap;
  params.quasi_online = order->quasi_online;
  params.objective = order->objective;
  params.progress = options.progress;
  params.jampack.quality = order->quality.value_or(options.quality);
  params.jampack.search_time = order->search_time;
  params.threads = options.threads;
  if (!order->cell.empty()) {
    // The cell's reach filters candidate positions (api/cell_reach.h); ticks -> m.
    std::optional<exec::Cell> cell = exec::ReferenceCell(order->cell);
    if (!cell) cell = options.stored_cell;
    if (!cell) {
      return Status::InvalidArgument("invalid order: /options/cell: no stored cell " + order->cell +
                                     " is known here");
    }
    params.accept_placement =
        ReachPredicate(*cell, 0.001 / TicksPerMm(*order), order->instance.bin().size);
    params.placement_rejected_reason = OutOfReachReason(order->cell);
  }
  if (options.new_solution) {
    const Dims bin_size = order->instance.bin().size;
    params.new_solution = [&options, bin_size](const Solution& best) {
      PlanSummary summary;
      summary.bins = static_cast<std::int64_t>(best.bins.size());
      for (const PackedBin& bin : best.bins) {
        summary.placed += static_cast<std::int64_t>(bin.placements.size());
      }
      summary.utilization = TotalUtilization(best, bin_size);
      options.new_solution(summary);
    };
  }
  Result<Solution> solution = Optimize(order->instance, params);
  if (!solution.ok()) {
    if (solution.status().code() == StatusCode::kCancelled) return Status::Cancelled("canceled");
    return solution.status();
  }
  const double elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  std::string text;
  nlohmann::json written;
  nlohmann::ordered_json plan;
  try {
    plan = PlanToJson(*order, *solution, params.planner, elapsed_ms);
    text = options.pretty ? PrettyJson(plan) + "\n" : plan.dump();
    written = nlohmann::json::parse(text);
  } catch (const std::exception& e) {  // nlohmann throws on text it cannot encode
    return Status::Internal(std::string("could not write the plan JSON: ") + e.what());
  }

  // Judge the text as written, so nothing lost in serialising can slip through.
  PlanVerification v = VerifyPlan(*order, written);
  if (!v.solution) {
    return Status::Internal("the plan does not read back: " + v.errors.Summary());
  }
  if (!v.report.ok()) {
    const std::size_t n = v.report.found.size();
    return Status::Internal("the plan failed the independent checker (" + std::to_string(n) +
                            (n == 1 ? " violation): " : " violations): ") +
                            Violations(v.report.found, v.report.capped));
  }
  if (!options.simulate.value_or(order->simulate)) return text;

  // The physics verdict of the checked plan, as read back, added to the document.
  sim::Settings settings;
  settings.shake_g = order->shake_g;
  Result<std::vector<BinSimulation>> simulated = SimulateBins(*order, *v.solution, settings);
  if (!simulated.ok()) {
    return Status(simulated.status().code(), "options.simulate: " + simulated.status().message());
  }
  try {
    plan["simulation"] = SimulationToJson(*simulated, settings);
    return options.pretty ? PrettyJson(plan) + "\n" : plan.dump();
  } catch (const std::exception& e) {
    return Status::Internal(std::string("could not write the plan JSON: ") + e.what());
  }
}

}  // namespace jp::api
