// Planner::kAuto: the registered offline multi-bin planners one after another, within the one
// time and work budget, keeping the best plan by PlanObjective (ties: the earlier planner).
// Each planner uses Params::threads for its own candidates.
#include <optional>

#include "core/planners/planner.h"
#include "core/planners/registry.h"

namespace jp {

Result<std::vector<PackedBin>> PackAuto(const Instance& instance, const std::vector<Unit>& units,
                                        const StabilityContext& stability, RunControl& control,
                                        const Params& params) {
  std::optional<std::vector<PackedBin>> best;
  PlanObjective best_objective;
  for (const PlannerEntry& entry : PlannerRegistry()) {
    if (!entry.joins_auto) continue;
    control.RestartProgress();  // placed counts restart with each planner
    Result<std::vector<PackedBin>> bins = entry.plan(instance, units, stability, control, params);
    if (!bins.ok()) {
      // Out of time: the best complete plan so far stands, if there is one.
      if (bins.status().code() == StatusCode::kDeadlineExceeded && best) break;
      return bins.status();
    }
    const PlanObjective objective = ObjectiveOf(*bins);
    if (!best || objective.BetterThan(best_objective)) {
      best = std::move(bins).value();
      best_objective = objective;
    }
  }
  if (!best) return Status::Internal("no registered planner joins auto");
  return std::move(*best);
}

}  // namespace jp
