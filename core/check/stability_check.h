// The checker's stability rules (core/check/checker.h lists them), re-derived from the plan
// alone: its own contact search, load path, hulls and equilibrium LP. It shares no code with the
// planners' stability model; it uses only the documented mass rule (core/stability/mass.h), the
// generic LP wrapper (core/stability/lp.h) and Boost.Geometry for the contact hulls.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/check/checker.h"
#include "core/model/instance.h"
#include "core/model/solution.h"

namespace jp {

// Where the stability checks report: the checker's capped violation list.
class ViolationSink {
 public:
  virtual ~ViolationSink() = default;
  virtual bool full() const = 0;  // past the cap: checks may stop
  virtual void Add(Violation violation) = 0;
};

// What the equilibrium checks cost (for measurements and tests).
struct StabilityCheckStats {
  std::int64_t lp_solves = 0;
  std::int64_t floor_steps = 0;  // gravity-only steps adding a unit on the floor: no LP needed
  std::int64_t larger_set_solves = 0;   // a partial LP failed and a larger set was solved
  std::int64_t whole_stack_solves = 0;  // fallbacks from a partial LP to the whole stack
  double lp_seconds = 0;                // inside SolveLp
};

// Checks bin `bin` (`packed` = solution.bins[bin]) against every stability rule. `masses` are
// StabilityMasses(instance). Placements must name valid items and have positive sizes (the
// caller reports those first and skips the bin otherwise).
void CheckBinStability(const Instance& instance, const std::vector<double>& masses, std::size_t bin,
                       const PackedBin& packed, const CheckTolerances& tolerances,
                       ViolationSink& out, StabilityCheckStats* stats = nullptr);

// Whether a unit of `item` can stand alone on the floor of an empty bin, at the bin's origin
// corner, in some allowed rotation that fits the bin, under the order's com and equilibrium
// rules (always at kSupport). The checker's volume lower bound counts only such units, as a
// planner must leave the others unpacked.
bool StandsAloneInEmptyBin(const Instance& instance, const std::vector<double>& masses, int item);

}  // namespace jp
