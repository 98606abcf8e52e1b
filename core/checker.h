// Independent plan checker: shares no code path with the planners (only the plain model types),
// so a planner bug cannot hide behind the same bug here.
#pragma once

#include <string>
#include <vector>

#include "core/instance.h"
#include "core/solution.h"

namespace jp {

struct CheckReport {
  std::vector<std::string> violations;  // empty means the plan is valid
  bool ok() const { return violations.empty(); }
};

// Checks: every placement inside the bin; size a rotation the item allows; no two placements in
// a bin overlap (exact); bin weight within max_weight; declared support equals the recomputed
// support and is >= min_support; every unit accounted for exactly once (placed or unpacked);
// each bin's sequences are 0..k-1 and buildable from above; top_down_buildable and
// volume_lower_bound agree with the plan.
CheckReport CheckPlan(const Instance& instance, const Solution& solution);

}  // namespace jp
