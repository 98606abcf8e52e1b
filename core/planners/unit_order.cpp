#include <algorithm>

#include "core/planners/planner.h"

namespace jp {

void SortByBaseAreaThenHeight(const Instance& instance, std::vector<Unit>& units) {
  const auto& items = instance.items();
  std::stable_sort(units.begin(), units.end(), [&](const Unit& a, const Unit& b) {
    const Dims& da = items[a.item].size;
    const Dims& db = items[b.item].size;
    if (BaseArea(da) != BaseArea(db)) return BaseArea(da) > BaseArea(db);
    return da[2] < db[2];
  });
  KeepPickClassOrder(instance, units);
}

void KeepPickClassOrder(const Instance& instance, std::vector<Unit>& units) {
  const auto& items = instance.items();
  if (std::none_of(units.begin(), units.end(),
                   [&](const Unit& u) { return items[u.item].pick_class > 0; })) {
    return;
  }
  std::stable_sort(units.begin(), units.end(), [&](const Unit& a, const Unit& b) {
    return items[a.item].pick_class < items[b.item].pick_class;
  });
}

}  // namespace jp
