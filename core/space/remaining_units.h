// Lower bounds on what any not-yet-placed unit needs, so planners can discard free space and
// bins that no remaining unit could use (the pruning that keeps large orders fast).
#pragma once

#include <vector>

#include "core/planners/planner.h"

namespace jp {

class RemainingUnits {
 public:
  // `units` in the order they will be placed.
  RemainingUnits(const Instance& instance, const std::vector<Unit>& units);
  // Smallest edge and volume over units[k..].
  Length min_edge(std::size_t k) const {
    return k < min_edge_.size() ? min_edge_[k] : kMaxTicks + 1;
  }
  Volume min_volume(std::size_t k) const {
    return k < min_volume_.size() ? min_volume_[k]
                                  : VolumeOf(Dims{kMaxTicks, kMaxTicks, kMaxTicks});
  }

 private:
  std::vector<Length> min_edge_;
  std::vector<Volume> min_volume_;
};

}  // namespace jp
