// The tick: the unit of the core's integer geometry. Chosen per order so that given sizes are
// whole numbers of ticks whenever that is possible with 1, 10, 100 or 1000 ticks per unit.
#pragma once

#include <vector>

#include "core/model/geometry.h"

namespace jp::api {

// True if `v` is a whole number within 1e-9 relative tolerance.
bool IsWhole(double v);

// The smallest 10^k (k = 0..3) that makes every size whole and keeps it <= kMaxTicks; if there is
// none, the finest scale that stays <= kMaxTicks (sizes are then rounded, see the To*Ticks below).
double ChooseTicksPerUnit(const std::vector<double>& sizes);

// Whole results are exact; otherwise items round up and bins round down, so that a plan that is
// valid on the grid is valid for the true sizes (no overlap, no overhang).
Length ItemTicks(double size, double ticks_per_unit);
Length BinTicks(double size, double ticks_per_unit);

}  // namespace jp::api
