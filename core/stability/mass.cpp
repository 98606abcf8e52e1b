#include "core/stability/mass.h"

#include <algorithm>

namespace jp {

std::vector<double> StabilityMasses(const Instance& instance) {
  const auto& items = instance.items();
  double weighed_kg = 0, weighed_volume = 0, largest_volume = 0;
  for (const ItemType& it : items) {
    const double v = static_cast<double>(VolumeOf(it.size));
    largest_volume = std::max(largest_volume, v);
    if (it.weight > 0) {
      weighed_kg += it.weight * static_cast<double>(it.quantity);
      weighed_volume += v * static_cast<double>(it.quantity);
    }
  }
  const double density = weighed_volume > 0 ? weighed_kg / weighed_volume : 1.0 / largest_volume;
  std::vector<double> out;
  out.reserve(items.size());
  for (const ItemType& it : items) {
    out.push_back(it.weight > 0 ? it.weight : density * static_cast<double>(VolumeOf(it.size)));
  }
  return out;
}

}  // namespace jp
