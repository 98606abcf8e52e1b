// The quasi-online policy (thesis 002, §3-3 and Appendix A, QOP-Recurse): units arrive in an
// order the robot does not choose, with `lookahead` next ones known; each placement is chosen
// so that as many of the remaining arrival orders as possible can still be packed, the oracle
// being heightmap minimization (core/planners/heightmap/). One bin open at a time.
//
// It is an OnlinePlanner (core/planners/online.h): the session API and the offline
// "quasi-online" planner drive it through Propose/Commit; a restart rebuilds it by replaying
// the committed placements with Commit (which never searches).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/optimize.h"
#include "core/planners/online.h"
#include "core/stability/stability_model.h"

namespace jp {

// What the decisions cost and how they were taken, for a plan's stats and a session's state.
struct QuasiOnlineStats {
  std::int64_t decisions = 0;     // Propose calls answered with a placement or nullopt
  std::int64_t fallbacks = 0;     // of them, taken by the oracle alone (budget out, or no tree)
  std::int64_t oracle_calls = 0;  // plans asked of the oracle (Offline-Pack, the thesis's
                                  // "planner calls") while searching the policy tree
  double max_decision_ms = 0;     // wall time of the slowest decision
  double total_decision_ms = 0;
};

class QuasiOnlinePlanner : public OnlinePlanner {
 public:
  virtual QuasiOnlineStats Stats() const = 0;
};

// Items as for MakeHeightmapOnline's stability form: elements of the context's instance's
// items(), whose quantities bound the arrivals. The item proposed must be one of them (by
// address); `lookahead` and `still_to_come` may hold copies (matched by sku and size). In
// Propose, `still_to_come` excludes the unit being proposed and includes the lookahead's units
// (any not in it are added); its quantities are the units of each type that may still come.
// OpenBin closes the open bin (one at a time); with window_units > 0 Propose answers nullopt
// once the bin holds that many units. The work bounds are in quasi_online.cpp's header. Reads
// params.quasi_online, params.heightmap (the oracle) and params.threads (the tree search). The
// context must outlive the planner.
std::unique_ptr<QuasiOnlinePlanner> MakeQuasiOnline(const StabilityContext& stability,
                                                    const Params& params);

class RunControl;
struct Unit;
// Planner::kQuasiOnline offline (pack_quasi_online.cpp): the units arrive in the given order
// (Jampack's sort first when options.sort_items), each with the next params.quasi_online
// .lookahead known; a unit that fits no more in the open bin closes it and opens the next.
// The decisions' figures go to RunControl::SetDecisionStats.
Result<std::vector<PackedBin>> PackQuasiOnline(const Instance& instance,
                                               const std::vector<Unit>& units,
                                               const StabilityContext& stability,
                                               RunControl& control, const Params& params);

}  // namespace jp
