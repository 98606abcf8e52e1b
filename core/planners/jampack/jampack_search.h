// Improvement on top of Jampack: the paper's Algorithm 1 is one pass over one unit order, and the
// paper notes other sort orders (Crainic et al.) can be used. This tries a small portfolio of
// sort orders, then perturbs the best order (moving the units of the emptiest bin to the front,
// swapping units of different bins) and re-runs the pass, keeping a new order when it needs no
// more bins and fills the bins no less unevenly (sum of squared fill fractions). Every candidate is
// a complete Jampack pass, so every plan is a Jampack plan. Orders keep pick-class order
// (KeepPickClassOrder). At kEquilibrium the search screens orders at kCom (cheap, no LPs) and
// decodes only the best few (kEquilibriumFinalists) at kEquilibrium: a plan it returns or offers
// has always been built at the requested level.
#pragma once

#include <vector>

#include "core/planners/planner.h"

namespace jp {

inline constexpr int kEquilibriumFinalists = 3;

// One pass of Algorithm 1 over `order` (no sorting). `control` may be null (no ticks); `accept`
// (Params::accept_placement) may be null.
Result<std::vector<PackedBin>> JampackPass(const Instance& instance, const std::vector<Unit>& order,
                                           const StabilityContext& stability, RunControl* control,
                                           const PlacementPredicate* accept);

// Tries up to `orders` further orders after the pass over `first`, whose plan is `best` (built
// at `stability`'s level).
Result<std::vector<PackedBin>> SearchJampackOrders(
    const Instance& instance, std::vector<Unit> first, std::vector<PackedBin> best, int orders,
    std::uint64_t seed, const StabilityContext& stability, RunControl& control);

}  // namespace jp
