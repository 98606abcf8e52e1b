// The VMAC competition's "as planned" palletizing score (ICRA 2012), as a plan report: the
// definitions are in ../shared/data/vmac/README.md (copied into docs/palletizing-score.md).
// Pure: a pallet's placements in, every term out. Used by the layered planner to rank its
// variants, by `auto` as a tie-break on pallets, by the plan report and by `jampacker score`.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/model/geometry.h"
#include "core/model/instance.h"
#include "core/model/solution.h"

namespace jp {

// One value function of the scorer's config (scoreAsPlannedConfig1.xml): 1 on [best - width/2,
// best + width/2], falling linearly to 0 over `taper` on the given side(s) and 1 beyond the
// mesa on a side that does not taper (kPlus: 1 below best; kMinus: 1 above). taper 0: a step.
struct ScoreValueFunction {
  enum class Side { kPlus, kMinus, kBoth };
  double best = 0, width = 0, taper = 1;
  Side side = Side::kBoth;
  double operator()(double raw) const;
};

// Weights and value functions; the defaults are Config1 except lengths, which are ticks: the
// caller sets overhang's taper (10 mm in Config1) in its own ticks.
struct ScoreConfig {
  double w_right_stuff = 1;  // multiplicative
  double w_overhang = 1, w_volume_density = 1, w_overlap_fraction = 1, w_connections_below = 1,
         w_cog_height = 1, w_cog_offset = 1;
  ScoreValueFunction overhang{0, 0, 10, ScoreValueFunction::Side::kPlus};           // ticks
  ScoreValueFunction connections_below{3, 0, 3, ScoreValueFunction::Side::kMinus};  // boxes
  ScoreValueFunction cog_offset{1, 0.1, 1, ScoreValueFunction::Side::kBoth};        // o
};

// A rule the scorer counts as an error (each once per box and kind).
// Kinds: "unordered" (an article not ordered, or more copies than ordered), "sequence"
// (PackSequence not consecutive from 1), "overhang" (once per box and side beyond the allowed
// overhang), "support" (under 40 % of the base supported), "rests_on_later", "intersects" (an
// earlier box, or below the deck), "weight" and "height" (once per pallet, over its limit).
struct ScoreError {
  int box = 0;          // index into the scored placements; -1 for a package not placed
  std::string kind;     // one of the kinds above
  std::string message;  // in words
};

struct PalletScore {
  double score = 0;  // 100 x right_stuff x weighted mean of the six additive terms
  double right_stuff = 0;
  std::int64_t boxes = 0, errors = 0, missing = 0;
  // raw -> value, as the competition's scorer reports them
  double overhang_raw = 0, overhang = 0;  // largest protrusion beyond the pallet, ticks
  double volume_density = 0;
  double overlap_fraction = 0;
  double connections_below_raw = 0, connections_below = 0;
  double cog_inverse_relative_height = 0;
  double cog_relative_offset_raw = 0, cog_relative_offset = 0;
  double height = 0;                   // stack height, ticks
  double weight = 0;                   // kg
  std::array<double, 3> cog{};         // ticks, pallet corner origin
  std::array<double, 2> cog_offset{};  // mass-weighted offset from the centre / half-size
  std::vector<ScoreError> error_list;
};

// Scores one pallet of `instance` (its bin is the pallet; its overhang the allowed one).
// `missing`: ordered units not in this pallet's pack list (0 when scoring one pallet of a
// multi-pallet plan on its own).
// The scored order is the placements' order (as a pack list lists them); each placement's
// `sequence` is its PackSequence - 1. Boxes without weight (all 0) are weighed by volume.
PalletScore ScorePallet(const Instance& instance, const PackedBin& pallet, std::int64_t missing,
                        const ScoreConfig& config = {});

// As ScorePallet, for a pack list that also lists `foreign` packages of articles the order does
// not have (not placements, so outside the geometry): each counts as a box and an error.
PalletScore ScorePackList(const Instance& instance, const PackedBin& pallet, std::int64_t missing,
                          std::int64_t foreign, const ScoreConfig& config = {});

}  // namespace jp
