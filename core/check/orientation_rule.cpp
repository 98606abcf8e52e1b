#include "core/check/orientation_rule.h"

#include <algorithm>

namespace jp {

std::vector<Dims> CheckedOrientations(const ItemType& item) {
  const Dims& s = item.size;
  std::vector<Dims> out;
  // Every axis may stand vertical: upright (z) with both yaws, then x and y, each both ways.
  for (int up = 2; up >= 0; --up) {
    const bool vertical_ok = (item.allowed_vertical >> up) & 1;
    const bool rotation_ok = item.rotation == Rotation::kAny || up == 2;
    if (!vertical_ok || !rotation_ok) continue;
    const int a = up == 0 ? 1 : 0, b = up == 2 ? 1 : 2;  // the two lying axes
    const Dims yaws[2] = {{s[a], s[b], s[up]}, {s[b], s[a], s[up]}};
    const int count = item.rotation == Rotation::kNone ? 1 : 2;
    for (int k = 0; k < count; ++k) {
      if (std::find(out.begin(), out.end(), yaws[k]) == out.end()) out.push_back(yaws[k]);
    }
  }
  return out;
}

bool OrientationAllowed(const ItemType& item, const Dims& placed) {
  const std::vector<Dims> allowed = CheckedOrientations(item);
  return std::find(allowed.begin(), allowed.end(), placed) != allowed.end();
}

}  // namespace jp
