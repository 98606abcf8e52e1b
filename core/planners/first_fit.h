// The first-fit-over-open-bins skeleton Jampack and EP-FFD share (Agarwal et al., Algorithm 1;
// Crainic et al.'s EP-FFD has the same shape): each unit goes to the first open bin, in opening
// order, where the planner's candidate policy finds a place; otherwise a new bin is opened.
// What differs, the free-space model and the order of candidate corners, is the policy:
//
//   struct Policy {
//     struct Bin;                                  // one open bin's state
//     Bin NewBin() const;
//     // Cheap necessary test: false means no orientation of the unit can fit.
//     bool MayFit(const Bin&, Volume volume, const Dims& sorted_extents) const;
//     // The first candidate that fits (its reservation, with a planning buffer), is supported,
//     // passes the bin's stability filter and the placement predicate (Params::accept_placement,
//     // given the plan's bin index); `item` indexes the instance. Returns the real box's corner.
//     std::optional<PlacementCandidate> FirstFit(const Bin&, const std::vector<Dims>& orientations,
//                                                int item, double weight, int bin_index) const;
//     // FirstFit and MayFit depend only on the bin's state (changed by Place and Prune alone,
//     // Prune only taking candidates away) and the item, apart from the placement predicate: a bin
//     // that refused a unit and took none since refuses the next unit of that item too.
//     bool Filters() const;  // true: a placement predicate may reject even an empty bin's spots
//     void Place(Bin&, const Box& placed, int item, double weight) const;
//     // Drops free space no unit with edges >= min_edge and volume >= min_volume could use.
//     void Prune(Bin&, Length min_edge, Volume min_volume) const;
//     // No remaining unit fits: close it. Depends on the bin's state and min_volume alone.
//     bool Spent(const Bin&, Volume min_volume) const;
//   };
#pragma once

#include <algorithm>
#include <optional>
#include <vector>

#include "core/planners/planner.h"
#include "core/space/remaining_units.h"

namespace jp {

// One pass over `units` in the given order. `control` may be null (no ticks).
template <class Policy>
Result<std::vector<PackedBin>> FirstFitPass(const Instance& instance,
                                            const std::vector<Unit>& units, const Policy& policy,
                                            RunControl* control) {
  struct OpenBin {
    int index;  // into the result
    typename Policy::Bin state;
  };
  // The placement predicate is the caller's: it is asked about every candidate, as before.
  const bool remember_refusals = !policy.Filters();
  const RemainingUnits remaining(instance, units);
  std::vector<PackedBin> result;
  std::vector<OpenBin> open;  // bins that may still take a unit, in opening order
  // refused[i]: the item whose last unit open[i] refused since its last placement (-1: none).
  // Lines of many units would otherwise rescan every refusing bin once per unit; a dense array
  // of its own, since most units skip most bins on it alone.
  std::vector<int> refused;
  Volume spent_checked_at = -1;  // min_volume when every open bin was last asked Spent
  std::vector<Dims> orientations;
  int orientations_of = -1;
  Length pruned_edge = 0;
  Volume pruned_volume = 0;

  for (std::size_t k = 0; k < units.size(); ++k) {
    const Unit& u = units[k];
    const ItemType& item = instance.items()[u.item];
    if (orientations_of != u.item) {
      orientations = AllowedOrientations(item);
      orientations_of = u.item;
    }
    const Volume volume = VolumeOf(item.size);
    Dims sorted = item.size;
    std::sort(sorted.begin(), sorted.end());

    std::optional<PlacementCandidate> fit;
    std::size_t target = open.size();
    for (std::size_t b = 0; b < open.size(); ++b) {
      if (remember_refusals && refused[b] == u.item) continue;
      if (policy.MayFit(open[b].state, volume, sorted))
        fit = policy.FirstFit(open[b].state, orientations, u.item, item.weight, open[b].index);
      if (fit) {
        target = b;
        break;
      }
      refused[b] = u.item;
    }
    if (target == open.size()) {  // Algorithm 1 lines 15-18: open a new bin
      result.emplace_back();
      open.push_back({static_cast<int>(result.size()) - 1, policy.NewBin()});
      refused.push_back(-1);
      fit = policy.FirstFit(open[target].state, orientations, u.item, item.weight,
                            open[target].index);
      if (!fit && policy.Filters()) {
        // The placement predicate accepts no spot of an empty bin: the unit is left out, and
        // Optimize reports it unpacked (Params::placement_rejected_reason).
        open.pop_back();
        refused.pop_back();
        result.pop_back();
        if (control) {
          if (Status s = control->Tick(static_cast<std::int64_t>(k + 1)); !s.ok()) return s;
        }
        continue;
      }
      // Optimize moves units that fit no empty bin (size, weight, stability alone) to unpacked.
      if (!fit) return Status::Internal("unit of sku '" + item.sku + "' does not fit an empty bin");
    }

    const Box placed = BoxAt(fit->at, fit->size);
    policy.Place(open[target].state, placed, u.item, item.weight);
    refused[target] = -1;
    result[open[target].index].placements.push_back(
        {u.item, u.unit, fit->at, fit->size, 0, fit->support});

    // Free space no remaining unit fits is dead weight for every later scan; bins left with
    // none are closed. Other bins are re-pruned only when the bound has grown noticeably.
    const Length min_edge = remaining.min_edge(k + 1);
    const Volume min_volume = remaining.min_volume(k + 1);
    policy.Prune(open[target].state, min_edge, min_volume);
    bool all_changed = false;
    if (min_edge > pruned_edge || min_volume > 2 * pruned_volume) {
      for (OpenBin& bin : open) policy.Prune(bin.state, min_edge, min_volume);
      pruned_edge = min_edge;
      pruned_volume = min_volume;
      all_changed = true;
    }
    // Spent depends on a bin's state and min_volume alone: with neither changed, only the
    // target can have become spent.
    if (all_changed || min_volume != spent_checked_at) {
      std::size_t kept = 0;
      for (std::size_t b = 0; b < open.size(); ++b) {
        if (policy.Spent(open[b].state, min_volume)) continue;
        if (kept != b) {
          open[kept] = std::move(open[b]);
          refused[kept] = refused[b];
        }
        ++kept;
      }
      open.erase(open.begin() + static_cast<std::ptrdiff_t>(kept), open.end());
      refused.resize(kept);
      spent_checked_at = min_volume;
    } else if (policy.Spent(open[target].state, min_volume)) {
      open.erase(open.begin() + static_cast<std::ptrdiff_t>(target));
      refused.erase(refused.begin() + static_cast<std::ptrdiff_t>(target));
    }

    if (control) {
      if (Status s = control->Tick(static_cast<std::int64_t>(k + 1)); !s.ok()) return s;
    }
  }
  return result;
}

}  // namespace jp
