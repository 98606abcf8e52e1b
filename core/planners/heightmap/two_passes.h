// Algorithm 6's two passes over one bin (thesis 002, Appendix A-1-2), shared by the cuboid and
// the voxel heightmap planners. Internal to core/planners/heightmap.
#pragma once

#include <vector>

#include "core/model/status.h"
#include "core/planners/planner.h"

namespace jp {

// Lines 7-15: every unit with its first orientation set; lines 16-27: those placed nowhere,
// with its last set (every orientation). `place(unit, first_set)` -> Result<bool>: whether it
// placed the unit. Returns the units still unplaced, in their order.
template <class Place>
Result<std::vector<Unit>> PlaceInTwoPasses(const std::vector<Unit>& units, Place&& place) {
  std::vector<Unit> deferred, left;
  for (const Unit& u : units) {
    Result<bool> ok = place(u, true);
    if (!ok.ok()) return ok.status();
    if (!*ok) deferred.push_back(u);
  }
  for (const Unit& u : deferred) {
    Result<bool> ok = place(u, false);
    if (!ok.ok()) return ok.status();
    if (!*ok) left.push_back(u);
  }
  return left;
}

}  // namespace jp
