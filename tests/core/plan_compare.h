// Comparing plans in tests: the same placements (item, unit, position, size) bin by bin.
#pragma once

#include <algorithm>
#include <string>
#include <tuple>
#include <vector>

#include "core/model/solution.h"

namespace jp::testing_plans {

using Key = std::tuple<int, std::int64_t, Length, Length, Length, Length, Length, Length>;

inline std::vector<std::vector<Key>> Layout(const std::vector<PackedBin>& bins) {
  std::vector<std::vector<Key>> out;
  for (const PackedBin& b : bins) {
    std::vector<Key> keys;
    for (const Placement& p : b.placements) {
      keys.emplace_back(p.item, p.unit, p.position.x, p.position.y, p.position.z, p.size[0],
                        p.size[1], p.size[2]);
    }
    std::sort(keys.begin(), keys.end());
    out.push_back(std::move(keys));
  }
  return out;
}

inline bool SamePlan(const Solution& a, const Solution& b) {
  return Layout(a.bins) == Layout(b.bins);
}

}  // namespace jp::testing_plans
