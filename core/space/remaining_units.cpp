#include "core/space/remaining_units.h"

#include <algorithm>

namespace jp {

RemainingUnits::RemainingUnits(const Instance& instance, const std::vector<Unit>& units)
    : min_edge_(units.size()), min_volume_(units.size()) {
  Length edge = kMaxTicks + 1;
  Volume volume = VolumeOf(Dims{kMaxTicks, kMaxTicks, kMaxTicks});
  for (std::size_t k = units.size(); k-- > 0;) {
    const Dims& d = instance.items()[units[k].item].size;
    edge = std::min({edge, d[0], d[1], d[2]});
    volume = std::min(volume, VolumeOf(d));
    min_edge_[k] = edge;
    min_volume_[k] = volume;
  }
}

}  // namespace jp
