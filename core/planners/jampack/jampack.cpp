// Jampack (Agarwal et al., Algorithm 1): first fit over open bins, their ICPs in (z, y, x) order
// and the allowed orientations; free space kept as ICP-BCP pairs (core/free_space.h).
#include <algorithm>
#include <optional>

#include "core/space/bin_contents.h"
#include "core/space/free_space.h"
#include "core/planners/jampack/jampack_search.h"
#include "core/planners/planner.h"
#include "core/space/remaining_units.h"

namespace jp {

namespace {

struct OpenBin {
  int index;  // into the result
  FreeSpace space;
  BinContents contents;
};

// Algorithm 1 lines 8-10: the first ICP (in priority order) that accommodates some orientation.
std::optional<PlacementCandidate> FirstFit(const OpenBin& bin, const std::vector<Dims>& orientations,
                                  double weight, const Instance& instance) {
  if (bin.contents.weight() + weight > instance.bin().max_weight) return std::nullopt;
  const double min_support = instance.options().min_support;
  for (const Box& c : bin.space.boxes()) {
    for (const Dims& d : orientations) {
      // canAccommodate
      if (c.hi.x - c.lo.x < d[0] || c.hi.y - c.lo.y < d[1] || c.hi.z - c.lo.z < d[2]) continue;
      const Box placed = BoxAt(c.lo, d);
      double support = bin.contents.SupportFraction(placed);
      if (support < min_support) continue;
      return PlacementCandidate{c.lo, d, support};
    }
  }
  return std::nullopt;
}

}  // namespace

Result<std::vector<PackedBin>> JampackPass(const Instance& instance, const std::vector<Unit>& units,
                                           RunControl* control) {
  const RemainingUnits remaining(instance, units);

  std::vector<PackedBin> result;
  std::vector<OpenBin> open;  // bins that may still take a unit, in opening order
  std::vector<Dims> orientations;
  int orientations_of = -1;
  Length pruned_edge = 0;
  Volume pruned_volume = 0;

  for (std::size_t k = 0; k < units.size(); ++k) {
    const Unit& u = units[k];
    const ItemType& item = instance.items()[u.item];
    if (orientations_of != u.item) {
      orientations = AllowedOrientations(item.size, item.rotation);
      orientations_of = u.item;
    }
    const Volume volume = VolumeOf(item.size);
    Dims sorted = item.size;
    std::sort(sorted.begin(), sorted.end());

    std::optional<PlacementCandidate> fit;
    OpenBin* target = nullptr;
    for (OpenBin& bin : open) {
      const Dims& room = bin.space.max_sorted_extents();  // cheap rejects
      if (bin.space.max_volume() < volume || sorted[0] > room[0] || sorted[1] > room[1] || sorted[2] > room[2]) {
        continue;
      }
      fit = FirstFit(bin, orientations, item.weight, instance);
      if (fit) {
        target = &bin;
        break;
      }
    }
    if (!target) {  // Algorithm 1 lines 15-18: open a new bin
      result.emplace_back();
      open.push_back({static_cast<int>(result.size()) - 1, FreeSpace(instance.bin().size), {}});
      target = &open.back();
      fit = FirstFit(*target, orientations, item.weight, instance);
      if (!fit) return Status::Internal("unit of sku '" + item.sku + "' does not fit an empty bin");
    }

    const Box placed = BoxAt(fit->at, fit->size);
    target->space.Place(placed);                      // updateICP + removeDuplicateICP
    target->contents.Add(placed, item.weight);
    result[target->index].placements.push_back({u.item, u.unit, fit->at, fit->size, 0, fit->support});

    // Free boxes no remaining unit fits are dead weight for every later scan; bins left with
    // none are closed. Other bins are re-pruned only when the bound has grown noticeably.
    const Length min_edge = remaining.min_edge(k + 1);
    const Volume min_volume = remaining.min_volume(k + 1);
    target->space.Prune(min_edge, min_volume);
    if (min_edge > pruned_edge || min_volume > 2 * pruned_volume) {
      for (OpenBin& bin : open) bin.space.Prune(min_edge, min_volume);
      pruned_edge = min_edge;
      pruned_volume = min_volume;
    }
    std::erase_if(open, [](const OpenBin& b) { return b.space.boxes().empty(); });

    if (control) {
      if (Status s = control->Tick(static_cast<std::int64_t>(k + 1)); !s.ok()) return s;
    }
  }
  return result;
}

Result<std::vector<PackedBin>> PackJampack(const Instance& instance, const std::vector<Unit>& given,
                                           RunControl& control, int search_orders, std::uint64_t seed) {
  std::vector<Unit> units = given;
  if (instance.options().sort_items) SortByBaseAreaThenHeight(instance, units);
  Result<std::vector<PackedBin>> first = JampackPass(instance, units, &control);
  if (!first.ok() || !instance.options().sort_items) return first;  // keep_order: the given order only
  if (search_orders < 0) {
    search_orders = AutoSearchOrders(static_cast<std::int64_t>(units.size()));
  }
  if (search_orders == 0) return first;
  return SearchJampackOrders(instance, std::move(units), std::move(first).value(), search_orders, seed, control);
}

}  // namespace jp
