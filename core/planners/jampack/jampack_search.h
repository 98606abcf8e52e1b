// Improvement on top of Jampack: the paper's Algorithm 1 is one pass over one unit order, and the
// paper notes other sort orders (Crainic et al.) can be used. The search is a biased random-key
// GA (core/search/brkga.h, Gonçalves & Resende 2013) whose decoder is that very pass: a
// chromosome's first keys give the unit order (ascending key, then KeepPickClassOrder), and when
// some item may turn, one key per item type gives the orientation its pass tries first at each
// corner (the paper's orientation order otherwise). Fitness is the adjusted bin count, bins plus
// the least-filled bin's fill fraction (fewest bins, then the emptiest weakest bin). The first
// generation holds the paper's order and a portfolio of sort orders (Crainic et al. 2008). Every
// candidate is a complete Jampack pass, so every plan it keeps is a Jampack plan; EP-FFD's plan
// is one more candidate (SearchBudget::with_ep_ffd), so the result never has more bins than it.
// At kEquilibrium the search screens orders at kCom (cheap, no LPs) and decodes its last few
// improvements (kEquilibriumFinalists) at kEquilibrium: a plan it returns or offers has always
// been built at the requested level.
#pragma once

#include <chrono>
#include <vector>

#include "core/planners/planner.h"

namespace jp {

inline constexpr int kEquilibriumFinalists = 3;

// One pass of Algorithm 1 over `order` (no sorting). `control` may be null (no ticks); `accept`
// (Params::accept_placement) may be null.
Result<std::vector<PackedBin>> JampackPass(const Instance& instance, const std::vector<Unit>& order,
                                           const StabilityContext& stability, RunControl* control,
                                           const PlacementPredicate* accept);

// The same pass, trying orientation `orientation_first[item]` (an index into
// AllowedOrientations of that item) first at every corner; 0 (or out of range) keeps the
// paper's order. Without a preference (all 0) it is JampackPass. `control` (may be null) ticks
// as in JampackPass, so a decode stops at its time budget or a cancel.
Result<std::vector<PackedBin>> JampackPassPreferring(const Instance& instance,
                                                     const std::vector<Unit>& order,
                                                     const std::vector<int>& orientation_first,
                                                     const StabilityContext& stability,
                                                     const PlacementPredicate* accept,
                                                     RunControl* control = nullptr);

struct SearchBudget {
  int decodes = 0;                    // candidate passes of the GA; 0: none
  bool with_ep_ffd = false;           // EP-FFD's plan is a candidate too
  std::chrono::milliseconds wall{0};  // the search stops after this (0: no own stop)
  std::uint64_t seed = 1;
  std::chrono::steady_clock::duration first_pass{0};  // how long the pass over `first` took
};

// Improves on the pass over `first` (the sorted units), whose plan is `best` (built at
// `stability`'s level). Also stops at Params::time_budget, Params::max_candidates and the volume
// lower bound.
Result<std::vector<PackedBin>> SearchJampackOrders(
    const Instance& instance, std::vector<Unit> first, std::vector<PackedBin> best,
    const SearchBudget& budget, const StabilityContext& stability, RunControl& control);

}  // namespace jp
