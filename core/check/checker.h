// Independent plan checker: shares no code path with the planners (only the plain model types),
// so a planner bug cannot hide behind the same bug here.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/model/instance.h"
#include "core/model/solution.h"

namespace jp {

// Where a violation lies, as array positions in the Solution (bins[bin].placements[index],
// unpacked[index]) or the order (items[index]), never as sequences, so that a reader can point
// into the plan document (the api side turns these into JSON pointers).
struct PlanLocation {
  enum class Kind { kPlacement, kBin, kUnpacked, kItem, kVolumeLowerBound, kTopDownBuildable };
  Kind kind = Kind::kTopDownBuildable;
  std::size_t bin = 0;    // kPlacement, kBin
  std::size_t index = 0;  // kPlacement: in the bin; kUnpacked: the entry; kItem: the order line
};

// Reads as: `where`: `message` [`other`]`tail`, e.g. "overlaps" + other.
struct Violation {
  PlanLocation where;
  std::string message;
  std::optional<PlanLocation> other;  // a second placement the message refers to
  std::string tail;                   // text after `other`
};

struct CheckReport {
  std::vector<Violation> found;         // empty means the plan is valid
  bool capped = false;                  // there were more than found.size() violations
  std::vector<std::string> violations;  // `found` in plain words (Describe), for logs
  bool ok() const { return found.empty(); }
};

// Plain-words text, e.g. "bin 0 placement 3" and "bin 0 placement 3: overlaps bin 0 placement 1".
std::string Describe(const PlanLocation& location);
std::string Describe(const Violation& violation);

// Checks: every placement inside the bin (a pallet: within its overhang beyond the footprint in
// x and y); size a rotation the item allows; no two placements in a bin overlap (exact); bin
// weight within max_weight; declared support equals the recomputed support (on a pallet's floor,
// the part of the base over the deck) and is >= min_support; every unit accounted for exactly
// once (placed or unpacked); each bin's sequences are 0..k-1 and buildable from above;
// top_down_buildable and volume_lower_bound agree with the plan (the bound counts units that fit
// an empty bin and, in strict mode, can stand alone in it: StandsAloneInEmptyBin).
// Beyond those, at every level: each placement's declared load and com_margin and each bin's
// cog equal the recomputed ones within `tolerances` (a plan document rounds them); no unit's
// load over its item's max_load; nothing on an unstackable unit; pick classes two or more apart
// keep their order in the sequence and in what rests on what; the bin's cog inside cog_window.
// With options.buffer > 0: no two units' buffer reservations (each real box grown by
// ceil(buffer x extent) along x and y, offset floor of half that) overlap.
// At kCom and kEquilibrium, for the stack at every step of the sequence: every unit's margin
// >= com_margin, and (kEquilibrium) a static equilibrium under every load case. Stability
// checks use the checker's own contact and LP code (core/check/stability_check.cpp; rules in
// docs/stability.md, "Checker"). Orders with shaped items (ItemType::shape) are checked on voxels
// instead of boxes for rotation, overlap, support, com, sequence, cog and the volume bound
// (core/check/voxel_check.h); such orders have no pick classes (the api refuses them).
struct CheckTolerances {
  // Plus 1e-9 of the bin's largest extent / total mass for floating-point order. Infinity:
  // that figure is not compared (the limits are still checked on the recomputed values).
  double length_ticks = 1e-6;  // com_margin, cog
  double mass_kg = 1e-6;       // load
};
CheckReport CheckPlan(const Instance& instance, const Solution& solution,
                      const CheckTolerances& tolerances = {});

}  // namespace jp
