// Support of placed items from a bin's final geometry, for the planners' output.
#pragma once

#include <optional>
#include <vector>

#include "core/model/solution.h"

namespace jp {

// Sets each placement's support to the fraction of its base resting on the floor or on the tops
// of the other placements. A planner knows a unit's support only when it places it; a unit
// placed later may fill the gap under an overhang, and the robot (which follows PlacementOrder,
// lower items first) then sees the larger final value. `deck` (DeckOf): on a pallet the floor
// supports only the part of a base over the deck.
void SetFinalSupport(std::vector<Placement>& placements,
                     const std::optional<Box>& deck = std::nullopt);

}  // namespace jp
