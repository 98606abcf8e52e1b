// Algorithm 6's two passes over one bin (thesis 002, Appendix A-1-2) and the 1-bounded bin loop
// around them, shared by the cuboid and the voxel heightmap planners. Internal to
// core/planners/heightmap.
#pragma once

#include <optional>
#include <vector>

#include "core/model/status.h"
#include "core/planners/planner.h"
#include "core/run_control.h"

namespace jp {

// Lines 7-15: every unit with its first orientation set; lines 16-27: those placed nowhere,
// with its last set (every orientation). `place(unit, first_set)` -> Result<bool>: whether it
// placed the unit. Returns the units still unplaced, in their order.
template <class Place>
Result<std::vector<Unit>> PlaceInTwoPasses(const std::vector<Unit>& units, Place&& place) {
  std::vector<Unit> deferred, left;
  for (const Unit& u : units) {
    Result<bool> ok = place(u, true);
    if (!ok.ok()) return ok.status();
    if (!*ok) deferred.push_back(u);
  }
  for (const Unit& u : deferred) {
    Result<bool> ok = place(u, false);
    if (!ok.ok()) return ok.status();
    if (!*ok) left.push_back(u);
  }
  return left;
}

// One bin open at a time: a fresh bin from `open_bin()`, the two passes over the remaining
// units with `place(bin, unit, first_set)` -> std::optional<Placement> (it updates the bin),
// and the units placed nowhere go on to the next bin. Counts one candidate plan, ticks `control`
// per placement and offers the plan. Optimize has moved units that fit no empty bin to
// unpacked, so a bin that takes nothing is an internal error.
template <class OpenBin, class Place>
Result<std::vector<PackedBin>> PackOneBinAtATime(const Instance& instance, std::vector<Unit> rest,
                                                 RunControl& control, OpenBin&& open_bin,
                                                 Place&& place) {
  control.CountCandidate();
  std::vector<PackedBin> result;
  std::int64_t placed = 0;
  while (!rest.empty()) {
    auto bin = open_bin();
    PackedBin out;
    Result<std::vector<Unit>> left =
        PlaceInTwoPasses(rest, [&](const Unit& u, bool first) -> Result<bool> {
          std::optional<Placement> p = place(bin, u, first);
          if (!p) return false;
          out.placements.push_back(*p);
          if (Status s = control.Tick(++placed); !s.ok()) return s;
          return true;
        });
    if (!left.ok()) return left.status();
    if (out.placements.empty()) {
      return Status::Internal("unit of sku '" + instance.items()[rest.front().item].sku +
                              "' does not fit an empty bin");
    }
    result.push_back(std::move(out));
    rest = std::move(*left);
  }
  control.Offer(result);
  return result;
}

}  // namespace jp
