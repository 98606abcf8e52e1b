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
    // What FirstFit's rejection tests need of each free box i of space.boxes(), made at the
    // first FirstFit after a change and emptied by Place and Prune: a bin refuses units for many
    // placements elsewhere between two of its own, so the support bound of a box is computed
    // once per change of its bin, not once per unit. Two arrays: the first test reads only the
    // extents, in every box of every open bin.
    mutable std::vector<Dims> sorted_extents;  // ascending
    // contents.CarriedPart(box), once asked (area < 0 before): bounds any candidate's support.
    mutable std::vector<BinContents::Carried> carried;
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

  Bin NewBin() const { return {FreeSpace(bin_.size), {}, BinStability(stability_), {}, {}}; }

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
    Reserved reserved;  // filled once a box passes the rejections below
    bool reserved_filled = false;
    const std::vector<Box>& boxes = bin.space.boxes();
    if (bin.sorted_extents.size() != boxes.size()) ComputeFacts(bin);
    // Every orientation's real box is a permutation of `sorted` with a base of at least
    // smallest_base; each reservation contains its real box.
    Dims sorted = orientations.front();
    std::sort(sorted.begin(), sorted.end());
    const double smallest_base = static_cast<double>(sorted[0] * sorted[1]);
    // Rejections before the exact tests, of candidates those would reject too (the plan is the
    // same, only found faster): a real box in c has sorted extents within c's, and its base
    // lies in c's at c's height, so its support is at most c's carried area and at most its
    // overlap with the carried part's bounds; double division rounds monotonically.
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const Box& c = boxes[i];
      const Dims& extents = bin.sorted_extents[i];
      if (sorted[0] > extents[0] || sorted[1] > extents[1] || sorted[2] > extents[2]) continue;
      BinContents::Carried& carried = bin.carried[i];
      if (min_support_ > 0) {
        if (carried.area < 0) carried = bin.contents.CarriedPart(c);
        if (static_cast<double>(carried.area) / smallest_base < min_support_) continue;
      }
      if (!reserved_filled) {
        Reserve(orientations, reserved);
        reserved_filled = true;
      }
      for (std::size_t k = 0; k < orientations.size(); ++k) {
        const Dims& d = orientations[k];
        const Dims& r = reserved.size[k];
        // canAccommodate (the reservation)
        if (c.hi.x - c.lo.x < r[0] || c.hi.y - c.lo.y < r[1] || c.hi.z - c.lo.z < r[2]) continue;
        const Point at = Shifted(c.lo, reserved.offset[k]);
        const Box real = BoxAt(at, d);
        if (min_support_ > 0) {
          const Area bound = std::min(carried.area, FootprintOverlap(real, carried.bounds));
          if (static_cast<double>(bound) / static_cast<double>(BaseArea(d)) < min_support_)
            continue;
        }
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
    Reserved reserved;
    Reserve(orientations, reserved);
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
    bin.sorted_extents.clear();
    if (stability_) bin.stability.Add(placed, item);
  }
  bool Filters() const { return accept_ != nullptr; }
  void Prune(Bin& bin, Length min_edge, Volume min_volume) const {
    bin.space.Prune(min_edge, min_volume);
    bin.sorted_extents.clear();
  }
  bool Spent(const Bin& bin, Volume) const { return bin.space.boxes().empty(); }

 private:
  static void ComputeFacts(const Bin& bin) {
    bin.sorted_extents.clear();
    for (const Box& c : bin.space.boxes()) {
      Dims e{c.hi.x - c.lo.x, c.hi.y - c.lo.y, c.hi.z - c.lo.z};
      std::sort(e.begin(), e.end());
      bin.sorted_extents.push_back(e);
    }
    bin.carried.assign(bin.sorted_extents.size(), {-1, {}});
  }
  // Per orientation: the reservation's extents and the real box's offset in it.
  struct Reserved {
    std::array<Dims, 6> size;
    std::array<Point, 6> offset;
  };
  // Fills the first orientations.size() entries (at most 6) of `out`, which FirstFit leaves
  // uninitialised: it is made once per call, for every open bin.
  void Reserve(const std::vector<Dims>& orientations, Reserved& out) const {
    for (std::size_t k = 0; k < orientations.size() && k < 6; ++k) {
      out.size[k] = buffer_ > 0 ? ReservedSize(orientations[k], buffer_) : orientations[k];
      out.offset[k] = buffer_ > 0 ? ReservationOffset(orientations[k], buffer_) : Point{0, 0, 0};
    }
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
