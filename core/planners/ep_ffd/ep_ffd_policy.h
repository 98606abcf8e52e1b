// EP-FFD's candidate policy for the first-fit skeleton (core/planners/first_fit.h): extreme
// points in (z, y, x) order, each with its residual space (ep_ffd.cpp says how they are made).
// With a planning buffer, points, residual space and collisions are those of reservations
// (ReservedSize); support, stability and the placement predicate judge the real box.
#pragma once

#include <optional>
#include <vector>

#include "core/planners/planner.h"
#include "core/space/bin_contents.h"
#include "core/stability/stability_model.h"

namespace jp {

class EpFfdPolicy {
 public:
  struct ExtremePoint {
    Point at;
    Dims room;  // residual space along +x, +y, +z
  };
  struct Bin {
    BinContents contents;
    std::vector<ExtremePoint> points;  // sorted by (z, y, x) of `at`, unique
    Volume free_volume;
    BinStability stability;
  };

  // `stability` null or not strict: min_support is the only rule (no filter calls at all).
  // `accept` (may be null or empty: everything passes) is consulted for each candidate's real box.
  EpFfdPolicy(const BinType& bin, double min_support, const StabilityContext* stability = nullptr,
              double buffer = 0, const PlacementPredicate* accept = nullptr)
      : bin_(bin),
        min_support_(min_support),
        stability_(stability && stability->strict() ? stability : nullptr),
        buffer_(buffer),
        accept_(accept && *accept ? accept : nullptr) {}

  Bin NewBin() const {
    return {{}, {{Point{0, 0, 0}, bin_.size}}, VolumeOf(bin_.size), BinStability(stability_)};
  }
  bool MayFit(const Bin& bin, Volume volume, const Dims&) const {
    return bin.free_volume >= volume;
  }
  std::optional<PlacementCandidate> FirstFit(const Bin& bin, const std::vector<Dims>& orientations,
                                             int item, double weight, int bin_index = -1) const;
  void Place(Bin& bin, const Box& placed, int item, double weight) const;
  bool Filters() const { return accept_ != nullptr; }
  void Prune(Bin& bin, Length min_edge, Volume min_volume) const;
  bool Spent(const Bin& bin, Volume min_volume) const {
    return bin.points.empty() || bin.free_volume < min_volume;
  }

 private:
  BinType bin_;
  double min_support_;
  const StabilityContext* stability_;
  double buffer_;
  const PlacementPredicate* accept_;
};

}  // namespace jp
