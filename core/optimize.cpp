#include "core/optimize.h"

#include <algorithm>

#include "core/planners/planner.h"
#include "core/run_control.h"
#include "core/check/sequence.h"
#include "core/space/support.h"

namespace jp {

namespace {

bool FitsEmptyBin(const ItemType& item, const Dims& bin) {
  for (const Dims& d : AllowedOrientations(item.size, item.rotation)) {
    if (d[0] <= bin[0] && d[1] <= bin[1] && d[2] <= bin[2]) return true;
  }
  return false;
}

std::int64_t CeilDiv(Volume a, Volume b) { return static_cast<std::int64_t>((a + b - 1) / b); }

}  // namespace

Result<Solution> Optimize(const Instance& instance, const Params& params) {
  Solution solution;
  std::vector<Unit> units;
  Volume packable_volume = 0;
  const auto& items = instance.items();
  for (int i = 0; i < static_cast<int>(items.size()); ++i) {
    const ItemType& it = items[i];
    if (!FitsEmptyBin(it, instance.bin().size)) {
      solution.unpacked.push_back({i, it.quantity, "larger than the bin in every allowed rotation"});
      continue;
    }
    if (it.weight > instance.bin().max_weight) {
      solution.unpacked.push_back({i, it.quantity, "heavier than the bin's max_weight"});
      continue;
    }
    for (std::int64_t u = 0; u < it.quantity; ++u) units.push_back({i, u});
    packable_volume += VolumeOf(it.size) * it.quantity;
  }
  solution.volume_lower_bound = CeilDiv(packable_volume, VolumeOf(instance.bin().size));

  RunControl control(params, static_cast<std::int64_t>(units.size()));
  Result<std::vector<PackedBin>> bins = params.planner == Planner::kJampack
                                            ? PackJampack(instance, units, control, params.search_orders, params.seed)
                                            : PackEpFfd(instance, units, control);
  if (!bins.ok()) return bins.status();
  solution.bins = std::move(bins).value();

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
    return Status::Internal("placement planner produced a sequence that is not buildable from above");
  }
  return solution;
}

}  // namespace jp
