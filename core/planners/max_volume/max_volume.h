// Objective::kMaxVolume (container loading): as much of the order as fits into ONE bin, by a
// biased random-key genetic algorithm (Gonçalves & Resende 2013, core/search/brkga.h) over the
// decoder's input: the order of the units and each box type's first orientation. The decoder is the
// chosen first-fit planner's single-bin pass (Jampack's ICPs or EP-FFD's extreme points), so every
// plan keeps that planner's placement rules; the fitness is the loaded volume.
#pragma once

#include <cstdint>
#include <vector>

#include "core/optimize.h"
#include "core/planners/planner.h"

namespace jp {

// The search's work budget when Params::max_candidates is 0 (each candidate is one pass).
inline constexpr std::int64_t kMaxVolumeDefaultCandidates = 5000;

// The search's population (core/search/brkga.h's defaults otherwise: elite 10 %, mutants
// 15 %, elite inheritance 0.7).
inline constexpr int kMaxVolumePopulation = 40;

// Returns exactly one bin (possibly empty); the units not in it are what is left, reported by
// Optimize. Deterministic for a seed (Params::jampack.seed) whatever Params::threads is.
Result<std::vector<PackedBin>> PackMaxVolume(const Instance& instance,
                                             const std::vector<Unit>& units,
                                             const StabilityContext& stability, RunControl& control,
                                             const Params& params);

}  // namespace jp
