#include "core/optimize.h"

#include <algorithm>

#include "core/check/sequence.h"
#include "core/planners/planner.h"
#include "core/planners/registry.h"
#include "core/run_control.h"
#include "core/space/support.h"

namespace jp {

namespace {

bool FitsEmptyBin(const ItemType& item, const Dims& bin) {
  for (const Dims& d : AllowedOrientations(item.size, item.rotation)) {
    if (d[0] <= bin[0] && d[1] <= bin[1] && d[2] <= bin[2]) return true;
  }
  return false;
}

// A planner's bins as a plan: placements in a buildable sequence, support from final geometry.
Result<Solution> Finish(Solution solution, std::vector<PackedBin> bins) {
  solution.bins = std::move(bins);
  for (PackedBin& bin : solution.bins) {
    std::vector<int> order = PlacementOrder(bin.placements);
    std::vector<Placement> sorted;
    sorted.reserve(order.size());
    for (int k = 0; k < static_cast<int>(order.size()); ++k) {
      sorted.push_back(bin.placements[order[k]]);
      sorted.back().sequence = k;
    }
    bin.placements = std::move(sorted);
    SetFinalSupport(bin.placements);  // units placed later may fill in under an overhang
    solution.top_down_buildable = solution.top_down_buildable && IsTopDownBuildable(bin.placements);
  }
  if (!solution.top_down_buildable) {
    // Never emit an unbuildable sequence silently: PlacementOrder guarantees buildability, so
    // reaching this is a bug in the core, reported as such.
    return Status::Internal(
        "placement planner produced a sequence that is not buildable from above");
  }
  return solution;
}

}  // namespace

PlanObjective ObjectiveOf(const std::vector<PackedBin>& bins) {
  PlanObjective out;
  out.bins = bins.size();
  for (std::size_t b = 0; b + 1 < bins.size(); ++b) out.volume_but_last += PackedVolume(bins[b]);
  return out;
}

Result<Solution> Optimize(const Instance& instance, const Params& params) {
  Solution solution;
  std::vector<Unit> units;
  Volume packable_volume = 0;
  const auto& items = instance.items();
  for (int i = 0; i < static_cast<int>(items.size()); ++i) {
    const ItemType& it = items[i];
    if (!FitsEmptyBin(it, instance.bin().size)) {
      solution.unpacked.push_back(
          {i, it.quantity, "larger than the bin in every allowed rotation"});
      continue;
    }
    if (it.weight > instance.bin().max_weight) {
      solution.unpacked.push_back({i, it.quantity, "heavier than the bin's max_weight"});
      continue;
    }
    for (std::int64_t u = 0; u < it.quantity; ++u) units.push_back({i, u});
    packable_volume += VolumeOf(it.size) * it.quantity;
  }
  solution.volume_lower_bound = VolumeLowerBound(packable_volume, instance.bin().size);

  RunControl control(
      params, static_cast<std::int64_t>(units.size()),
      [&solution](std::vector<PackedBin> bins) { return Finish(solution, std::move(bins)); });
  Result<std::vector<PackedBin>> bins =
      EntryOf(params.planner).plan(instance, units, control, params);
  if (!bins.ok()) return bins.status();
  return Finish(std::move(solution), std::move(bins).value());
}

}  // namespace jp
