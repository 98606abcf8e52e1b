// One packing job from start to finish, as a pure function the workers call: the service's limits
// and callbacks around the shared use case api::PackOrder (parse -> optimize -> check -> JSON).
// A plan that fails the checker is an internal error, never a success.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "api/pack_order.h"
#include "core/model/status.h"

namespace jp::service {

struct RunOptions {
  std::chrono::milliseconds time_budget{0};  // zero: unlimited
  std::int64_t max_units = 0;                // 0: the core's limit
  // Each better plan's summary as the planner finds it (on the planning thread). May be empty.
  std::function<void(const api::PlanSummary&)> new_solution;
  // The stored cell the order's options.cell names (StoredCellOfOrder), if any.
  std::optional<exec::Cell> stored_cell;
};

// Called as units are placed; returning false cancels the run. May be empty.
using ProgressFn = std::function<bool(std::int64_t placed, std::int64_t total)>;

// The plan JSON text, or: kInvalidArgument (order invalid), kDeadlineExceeded ("time budget of
// N ms exhausted after ..."), kCancelled ("canceled"), kInternal (checker rejected the plan).
Result<std::string> RunJob(const std::string& order_json, const RunOptions& options,
                           const ProgressFn& progress);

}  // namespace jp::service
