// The load path of a stack: what each unit carries and where its load's resultant lies relative
// to the convex hull of its contact region (the `com` level, and max_load at every level).
//
// Rules (docs/stability.md): a unit rests on the floor (its whole base) or on the tops of the
// units its base touches; each contact region is an exact integer rectangle. A unit's resultant
// is its own weight at its centre plus the shares of the units resting on it. A unit's total
// (own weight + carried) goes down to its supports split by contact area (the ratio method,
// thesis Eq. 3-6), each share acting at the point of that contact rectangle nearest the
// resultant. The margin is the signed distance from the resultant (x, y) to the edge of the
// convex hull of the contact rectangles (Boost.Geometry), > 0 inside.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "core/model/geometry.h"

namespace jp {

struct LoadPathUnit {
  double load = 0;    // kg resting on the unit's top, as the path carries it
  double margin = 0;  // ticks; NaN if the unit touches nothing below (min_support 0)
};

// `boxes` of one bin (any order, non-overlapping), `masses` kg per box. `deck` (DeckOf): a
// pallet's floor carries only the part of a base over it; nullopt: the whole base.
std::vector<LoadPathUnit> EvaluateLoadPath(const std::vector<Box>& boxes,
                                           const std::vector<double>& masses,
                                           const std::optional<Box>& deck = std::nullopt);

// The combined centre of gravity, ticks.
std::array<double, 3> CentreOfGravity(const std::vector<Box>& boxes,
                                      const std::vector<double>& masses);

}  // namespace jp
