// Jampack's candidate policy for the first-fit skeleton (core/planners/first_fit.h): free space
// as ICP-BCP pairs (core/space/free_space.h), candidates are the ICPs in (z, y, x) order, each
// tried in the allowed orientations (Algorithm 1 lines 8-10); at equilibrium under a lateral
// load, by the height of their tops instead (LowestFit). With a planning buffer the free space
// holds reservations (ReservedSize): a candidate is a reservation at an ICP, the unit's real box
// centred in it; support, stability and the placement predicate judge the real box.
#pragma once

#include <algorithm>
#include <array>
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
  // `accept` (may be null or empty: everything passes) is consulted for each candidate's real box.
  JampackPolicy(const BinType& bin, double min_support, const StabilityContext* stability = nullptr,
                double buffer = 0, const PlacementPredicate* accept = nullptr)
      : bin_(bin),
        min_support_(min_support),
        buffer_(buffer),
        accept_(accept && *accept ? accept : nullptr),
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
  // `bin_index`: the plan's bin, for the placement predicate.
  std::optional<PlacementCandidate> FirstFit(const Bin& bin, const std::vector<Dims>& orientations,
                                             int item, double weight, int bin_index = -1) const {
    if (bin.contents.weight() + weight > bin_.max_weight) return std::nullopt;
    if (low_first_) return LowestFit(bin, orientations, item, bin_index);
    const Reserved reserved = Reserve(orientations);
    for (const Box& c : bin.space.boxes()) {
      for (std::size_t k = 0; k < orientations.size(); ++k) {
        const Dims& d = orientations[k];
        const Dims& r = reserved.size[k];
        // canAccommodate (the reservation)
        if (c.hi.x - c.lo.x < r[0] || c.hi.y - c.lo.y < r[1] || c.hi.z - c.lo.z < r[2]) continue;
        const Point at = Shifted(c.lo, reserved.offset[k]);
        const Box real = BoxAt(at, d);
        const double support = bin.contents.SupportFraction(real);
        if (support < min_support_) continue;
        if (stability_ && !bin.stability.Admits(real, item)) continue;
        if (accept_ && !(*accept_)(bin_index, real, bin.contents.boxes())) continue;
        return PlacementCandidate{at, d, support};
      }
    }
    return std::nullopt;
  }

  // Under a lateral load (strict mode): the candidates in order of their tops, lowest first (ties
  // in ICP and orientation order), so that a bin grows layer by layer rather than in towers: a
  // pile's frontier has no neighbour on its outer side, so a tall one must stand alone there.
  std::optional<PlacementCandidate> LowestFit(const Bin& bin, const std::vector<Dims>& orientations,
                                              int item, int bin_index) const {
    struct Ranked {
      Length top;
      PlacementCandidate candidate;
    };
    const Reserved reserved = Reserve(orientations);
    std::vector<Ranked> ranked;
    for (const Box& c : bin.space.boxes()) {
      for (std::size_t k = 0; k < orientations.size(); ++k) {
        const Dims& d = orientations[k];
        const Dims& r = reserved.size[k];
        if (c.hi.x - c.lo.x < r[0] || c.hi.y - c.lo.y < r[1] || c.hi.z - c.lo.z < r[2]) continue;
        const Point at = Shifted(c.lo, reserved.offset[k]);
        const double support = bin.contents.SupportFraction(BoxAt(at, d));
        if (support < min_support_) continue;
        ranked.push_back({c.lo.z + d[2], {at, d, support}});
      }
    }
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const Ranked& a, const Ranked& b) { return a.top < b.top; });
    for (const Ranked& r : ranked) {
      const Box real = BoxAt(r.candidate.at, r.candidate.size);
      if (!bin.stability.Admits(real, item)) continue;
      if (accept_ && !(*accept_)(bin_index, real, bin.contents.boxes())) continue;
      return r.candidate;
    }
    return std::nullopt;
  }

  // `placed` is the real box; the free space loses its reservation.
  void Place(Bin& bin, const Box& placed, int item, double weight) const {
    const Box reservation = buffer_ > 0 ? ReservationOf(placed, buffer_) : placed;
    bin.space.Place(reservation);  // updateICP + removeDuplicateICP
    bin.contents.Add(placed, weight, reservation);
    if (stability_) bin.stability.Add(placed, item);
  }
  bool Filters() const { return accept_ != nullptr; }
  void Prune(Bin& bin, Length min_edge, Volume min_volume) const {
    bin.space.Prune(min_edge, min_volume);
  }
  bool Spent(const Bin& bin, Volume) const { return bin.space.boxes().empty(); }

 private:
  // Per orientation: the reservation's extents and the real box's offset in it.
  struct Reserved {
    std::array<Dims, 6> size;
    std::array<Point, 6> offset;
  };
  Reserved Reserve(const std::vector<Dims>& orientations) const {
    Reserved out{};
    for (std::size_t k = 0; k < orientations.size() && k < 6; ++k) {
      out.size[k] = buffer_ > 0 ? ReservedSize(orientations[k], buffer_) : orientations[k];
      out.offset[k] = buffer_ > 0 ? ReservationOffset(orientations[k], buffer_) : Point{0, 0, 0};
    }
    return out;
  }
  static Point Shifted(const Point& p, const Point& by) {
    return {p.x + by.x, p.y + by.y, p.z + by.z};
  }

  BinType bin_;
  double min_support_;
  double buffer_;
  const PlacementPredicate* accept_;
  const StabilityContext* stability_;
  bool low_first_;  // equilibrium under a lateral load: LowestFit
};

}  // namespace jp
