// Planner::kAuto: the registered offline multi-bin planners one after another, within the one
// time and work budget, keeping the best plan by PlanObjective (ties: the earlier planner).
// Pallets (BinType::is_pallet) also get the planners for pallets only (layered), and their
// plans are ranked by the number of pallets, then the mean VMAC score (layered::PlanRank).
// Each planner uses Params::threads for its own candidates. With a placement predicate only the
// planners that consult it run (ConsultsPlacementPredicate).
#include <optional>

#include "core/planners/layered/variants.h"
#include "core/planners/planner.h"
#include "core/planners/registry.h"
#include "core/run_control.h"

namespace jp {

Result<std::vector<PackedBin>> PackAuto(const Instance& instance, const std::vector<Unit>& units,
                                        const StabilityContext& stability, RunControl& control,
                                        const Params& params) {
  const bool pallet = instance.bin().is_pallet();
  Params own = params;
  own.layered.whole_order_jampack = false;  // auto runs Jampack itself
  std::optional<std::vector<PackedBin>> best;
  PlanObjective best_objective;
  layered::PlanRank best_rank;
  std::string best_variant;
  for (const PlannerEntry& entry : PlannerRegistry()) {
    if (!entry.joins_auto || (entry.pallets_only && !pallet)) continue;
    if (params.accept_placement && !ConsultsPlacementPredicate(entry.planner)) continue;
    control.RestartProgress();  // placed counts restart with each planner
    control.SetVariant("");
    Result<std::vector<PackedBin>> bins = entry.plan(instance, units, stability, control, own);
    if (!bins.ok()) {
      // Out of time: the best complete plan so far stands, if there is one.
      if (bins.status().code() == StatusCode::kDeadlineExceeded && best) break;
      return bins.status();
    }
    const PlanObjective objective = ObjectiveOf(*bins);
    bool better = !best || objective.BetterThan(best_objective);
    layered::PlanRank rank;
    if (pallet) {
      rank = layered::RankPlan(instance, *bins);
      better = !best || rank.BetterThan(best_rank);
    }
    if (better) {
      best = std::move(bins).value();
      best_objective = objective;
      best_rank = rank;
      best_variant = control.variant();
    }
  }
  if (!best) return Status::Internal("no registered planner joins auto");
  control.SetVariant(best_variant);
  return std::move(*best);
}

}  // namespace jp
