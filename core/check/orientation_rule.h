// The checker's own enumeration of the orientations an item's rules allow (rotation and
// allowed_vertical), independent of the planners' AllowedOrientations so that one shared bug
// cannot pass its own check.
#pragma once

#include <vector>

#include "core/model/instance.h"

namespace jp {

// The distinct extents, as placed, that the item's rotation and allowed_vertical admit.
std::vector<Dims> CheckedOrientations(const ItemType& item);
// True if `placed` is one of them.
bool OrientationAllowed(const ItemType& item, const Dims& placed);

}  // namespace jp
