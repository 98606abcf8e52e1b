#include "core/support.h"

#include <unordered_map>

namespace jp {

void SetFinalSupport(std::vector<Placement>& placements) {
  std::unordered_map<Length, std::vector<int>> by_top;
  for (int i = 0; i < static_cast<int>(placements.size()); ++i) {
    const Placement& p = placements[i];
    by_top[p.position.z + p.size[2]].push_back(i);
  }
  for (int i = 0; i < static_cast<int>(placements.size()); ++i) {
    Placement& p = placements[i];
    if (p.position.z == 0) {
      p.support = 1.0;
      continue;
    }
    Area resting = 0;
    auto it = by_top.find(p.position.z);
    if (it != by_top.end()) {
      const Box base = BoxAt(p.position, p.size);
      // Items ending at one height do not overlap in xy (they would overlap in 3D), so the
      // contact areas add up exactly.
      for (int j : it->second) {
        resting += FootprintOverlap(base, BoxAt(placements[j].position, placements[j].size));
      }
    }
    p.support = static_cast<double>(resting) / static_cast<double>(BaseArea(p.size));
  }
}

}  // namespace jp
