#include <algorithm>

#include "core/planners/planner.h"
#include "core/planners/quasi_online/quasi_online.h"
#include "core/run_control.h"

namespace jp {

Result<std::vector<PackedBin>> PackQuasiOnline(const Instance& instance,
                                               const std::vector<Unit>& given,
                                               const StabilityContext& stability,
                                               RunControl& control, const Params& params) {
  std::vector<Unit> units = given;
  if (instance.options().sort_items) SortByBaseAreaThenHeight(instance, units);
  const std::vector<ItemType>& items = instance.items();
  std::vector<std::int64_t> remaining(items.size(), 0);
  for (const Unit& u : units) ++remaining[u.item];
  const std::size_t lookahead =
      static_cast<std::size_t>(std::max(0, params.quasi_online.lookahead));

  control.CountCandidate();
  std::unique_ptr<QuasiOnlinePlanner> planner = MakeQuasiOnline(stability, params);
  planner->OpenBin();
  std::vector<PackedBin> bins(1);
  std::int64_t placed = 0;
  for (std::size_t k = 0; k < units.size(); ++k) {
    const Unit& u = units[k];
    --remaining[u.item];
    std::vector<ItemType> known;
    for (std::size_t n = k + 1; n < units.size() && n <= k + lookahead; ++n) {
      known.push_back(items[units[n].item]);
    }
    std::vector<ItemType> to_come;
    for (std::size_t t = 0; t < items.size(); ++t) {
      if (remaining[t] == 0) continue;
      to_come.push_back(items[t]);
      to_come.back().quantity = remaining[t];
    }
    const ItemType& item = items[u.item];
    std::optional<OnlinePlacement> p = planner->Propose(item, known, to_come);
    if (!p) {
      planner->OpenBin();
      bins.emplace_back();
      p = planner->Propose(item, known, to_come);
    }
    // Optimize moves units that fit no empty bin (size, weight, stability alone) to unpacked.
    if (!p) return Status::Internal("unit of sku '" + item.sku + "' does not fit an empty bin");
    planner->Commit(item, *p);
    bins.back().placements.push_back({u.item, u.unit, p->at, p->size, 0, p->support});
    if (Status s = control.Tick(++placed); !s.ok()) return s;
  }
  const QuasiOnlineStats s = planner->Stats();
  control.SetDecisionStats(
      {s.decisions, s.fallbacks, s.oracle_calls, s.max_decision_ms, s.total_decision_ms});
  std::erase_if(bins, [](const PackedBin& b) { return b.placements.empty(); });
  control.Offer(bins);
  return bins;
}

}  // namespace jp
