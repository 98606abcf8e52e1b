// The one "pack an order" use case, shared by `jampacker pack` and the service's workers:
// order text -> validated order -> Optimize -> plan JSON text -> that very text read back and
// judged by the independent checker (api/plan_verify.h). A plan that fails is never returned.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "api/order_json.h"
#include "core/model/status.h"
#include "executor/cell/cell.h"

namespace jp::api {

// What a best-so-far plan looks like from outside (for progress streams), without the plan.
struct PlanSummary {
  std::int64_t bins = 0;
  std::int64_t placed = 0;  // units in bins
  double utilization = 0;   // packed volume / (bins x bin volume)
};

struct PackOptions {
  OrderLimits limits;
  std::optional<Planner> planner;            // overrides the order's "planner" when set
  std::optional<bool> simulate;              // overrides the order's options.simulate when set
  std::chrono::milliseconds time_budget{0};  // zero: unlimited
  // Called as units are placed; returning false cancels the run. May be empty.
  std::function<bool(std::int64_t placed, std::int64_t total)> progress;
  // Called with a summary of each better plan the planner finds, on the planning thread (the
  // core's new_solution callback). May be empty.
  std::function<void(const PlanSummary&)> new_solution;
  bool pretty = false;  // PrettyJson plus a final newline (the CLI's file), else compact
  // The search's quality when the order's options.quality does not say (the service: kFast,
  // `jampacker pack`: kBalanced).
  Quality quality = Quality::kFast;
  int threads = 1;  // Params::threads: the search's candidate plans in parallel
  // The cell a stored options.cell id names, resolved by the caller (the service's worker, from
  // its cell store); an order naming a stored cell without it is refused (kInvalidArgument).
  std::optional<exec::Cell> stored_cell;
};

// The plan JSON text, or:
//   kInvalidArgument "invalid order: ..." with the field errors in *order_errors (if given);
//   Optimize's own errors (kInvalidArgument, kResourceExhausted, kDeadlineExceeded "time budget
//   of N ms exhausted after ...", kCancelled "canceled");
//   with order.simulate, the plan also carries "simulation" (api/simulation_json.h), run on the
//   checked plan; Simulate's errors come back with "options.simulate: " in front;
//   kInternal when the written plan does not read back or fails the checker (the message names
//   the first violations by JSON pointer into the plan).
Result<std::string> PackOrder(std::string_view order_text, const PackOptions& options,
                              ValidationErrors* order_errors = nullptr);

}  // namespace jp::api
