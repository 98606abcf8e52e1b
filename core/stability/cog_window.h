// A pallet's centre-of-gravity window (BinType::cog_window) applied to a finished bin. The
// planners do not steer towards the window while they place; a bin whose CoG lands outside it
// is mirrored (in x, y or both: mirroring keeps every other rule, since support, loads, margins,
// equilibrium with its symmetric load cases and the top-down sequence are all symmetric), and if
// no mirror image fits, it keeps the longest prefix of its sequence that fits; the rest is
// returned for the caller to report unpacked. A prefix of the sequence satisfies every rule the
// planner checked at each step, so truncating never breaks one.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "core/model/instance.h"
#include "core/model/solution.h"

namespace jp {

// Whether `cog` (ticks) with the bin's load height satisfies `window`.
bool InsideCogWindow(const CogWindow& window, const std::array<double, 3>& cog, Length load_height);

struct CogWindowFit {
  bool mirrored_x = false, mirrored_y = false;
  std::vector<Placement> removed;  // the sequence's tail, when no mirror image fitted
};

// Mirrors or truncates `bin` (placements carry `sequence`) until its CoG, computed with
// `masses` (per item), lies inside the instance's cog_window; nothing happens without a window.
// Sequences stay 0..k-1; load, com_margin and cog are left for the caller to recompute.
CogWindowFit FitCogWindow(const Instance& instance, const std::vector<double>& masses,
                          PackedBin& bin);

}  // namespace jp
