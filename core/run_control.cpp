#include "core/run_control.h"

#include <algorithm>

namespace jp {

RunControl::RunControl(const Params& params, std::int64_t total_units, Finisher finish)
    : params_(params),
      total_(total_units),
      deadline_(std::chrono::steady_clock::now() + params.time_budget),
      has_deadline_(params.time_budget.count() > 0),
      finish_(std::move(finish)) {}

Status RunControl::Tick(std::int64_t placed) {
  if (has_deadline_ && std::chrono::steady_clock::now() > deadline_) {
    return Status::DeadlineExceeded(
        "time budget of " + std::to_string(params_.time_budget.count()) + " ms exhausted after " +
        std::to_string(placed) + " of " + std::to_string(total_) + " units");
  }
  // Report about every 1 % (and at the end) so callbacks stay cheap for huge orders.
  if (params_.progress && (placed >= next_report_ || placed == total_)) {
    next_report_ = placed + std::max<std::int64_t>(1, total_ / 100);
    if (!params_.progress(placed, total_)) return Status::Cancelled("cancelled by caller");
  }
  return Status::Ok();
}

Status RunControl::Poll(std::int64_t placed) {
  next_report_ = placed;
  return Tick(placed);
}

bool RunControl::TakeCandidate() {
  if (params_.max_candidates > 0 && candidates_ >= params_.max_candidates) return false;
  ++candidates_;
  return true;
}

void RunControl::Offer(const std::vector<PackedBin>& bins) {
  if (!params_.new_solution || !finish_) return;
  const PlanObjective objective = ObjectiveOf(bins);
  if (offered_ && !objective.BetterThan(*offered_)) return;
  Result<Solution> plan = finish_(bins);
  if (!plan.ok()) return;  // Optimize reports the same failure for the final plan
  offered_ = objective;
  params_.new_solution(*plan);
}

}  // namespace jp
