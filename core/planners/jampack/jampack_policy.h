// Jampack's candidate policy for the first-fit skeleton (core/planners/first_fit.h): free space
// as ICP-BCP pairs (core/space/free_space.h), candidates are the ICPs in (z, y, x) order, each
// tried in the allowed orientations (Algorithm 1 lines 8-10); at equilibrium under a lateral
// load, by the height of their tops instead (LowestFit).
#pragma once

#include <algorithm>
#include <optional>
#include <vector>

#include "core/planners/planner.h"
#include "core/space/bin_contents.h"
#include "core/space/free_space.h"
#include "core/stability/stability_model.h"

namespace jp {

class JampackPolicy {
 public:
  struct Bin {
    FreeSpace space;
    BinContents contents;
    BinStability stability;
  };

  // `stability` null or not strict: min_support is the only rule (no filter calls at all).
  JampackPolicy(const BinType& bin, double min_support, const StabilityContext* stability = nullptr)
      : bin_(bin),
        min_support_(min_support),
        stability_(stability && stability->strict() ? stability : nullptr),
        low_first_(stability_ != nullptr &&
                   stability_->instance().options().stability.level ==
                       StabilityLevel::kEquilibrium &&
                   stability_->instance().options().stability.lateral_g > 0) {}

  Bin NewBin() const { return {FreeSpace(bin_.size), {}, BinStability(stability_)}; }

  bool MayFit(const Bin& bin, Volume volume, const Dims& sorted) const {
    const Dims& room = bin.space.max_sorted_extents();
    return bin.space.max_volume() >= volume && sorted[0] <= room[0] && sorted[1] <= room[1] &&
           sorted[2] <= room[2];
  }

  // The first ICP (in priority order) that accommodates some orientation.
  std::optional<PlacementCandidate> FirstFit(const Bin& bin, const std::vector<Dims>& orientations,
                                             int item, double weight) const {
    if (bin.contents.weight() + weight > bin_.max_weight) return std::nullopt;
    if (low_first_) return LowestFit(bin, orientations, item);
    for (const Box& c : bin.space.boxes()) {
      for (const Dims& d : orientations) {
        // canAccommodate
        if (c.hi.x - c.lo.x < d[0] || c.hi.y - c.lo.y < d[1] || c.hi.z - c.lo.z < d[2]) continue;
        const double support = bin.contents.SupportFraction(BoxAt(c.lo, d));
        if (support < min_support_) continue;
        if (stability_ && !bin.stability.Admits(BoxAt(c.lo, d), item)) continue;
        return PlacementCandidate{c.lo, d, support};
      }
    }
    return std::nullopt;
  }

  // Under a lateral load (strict mode): the candidates in order of their tops, lowest first (ties
  // in ICP and orientation order), so that a bin grows layer by layer rather than in towers: a
  // pile's frontier has no neighbour on its outer side, so a tall one must stand alone there.
  std::optional<PlacementCandidate> LowestFit(const Bin& bin, const std::vector<Dims>& orientations,
                                              int item) const {
    struct Ranked {
      Length top;
      PlacementCandidate candidate;
    };
    std::vector<Ranked> ranked;
    for (const Box& c : bin.space.boxes()) {
      for (const Dims& d : orientations) {
        if (c.hi.x - c.lo.x < d[0] || c.hi.y - c.lo.y < d[1] || c.hi.z - c.lo.z < d[2]) continue;
        const double support = bin.contents.SupportFraction(BoxAt(c.lo, d));
        if (support < min_support_) continue;
        ranked.push_back({c.lo.z + d[2], {c.lo, d, support}});
      }
    }
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const Ranked& a, const Ranked& b) { return a.top < b.top; });
    for (const Ranked& r : ranked) {
      if (bin.stability.Admits(BoxAt(r.candidate.at, r.candidate.size), item)) return r.candidate;
    }
    return std::nullopt;
  }

  void Place(Bin& bin, const Box& placed, int item, double weight) const {
    bin.space.Place(placed);  // updateICP + removeDuplicateICP
    bin.contents.Add(placed, weight);
    if (stability_) bin.stability.Add(placed, item);
  }
  void Prune(Bin& bin, Length min_edge, Volume min_volume) const {
    bin.space.Prune(min_edge, min_volume);
  }
  bool Spent(const Bin& bin, Volume) const { return bin.space.boxes().empty(); }

 private:
  BinType bin_;
  double min_support_;
  const StabilityContext* stability_;
  bool low_first_;  // equilibrium under a lateral load: LowestFit
};

}  // namespace jp
