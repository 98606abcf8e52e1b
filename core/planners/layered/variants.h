// The layered planner's variants (the paper's Section III-C, all tried) and how plans are
// ranked: fewest pallets, then the highest mean VMAC score (core/score/pallet_score.h).
#pragma once

#include <string>
#include <vector>

#include "core/model/instance.h"
#include "core/model/solution.h"
#include "core/optimize.h"
#include "core/planners/layered/layer.h"

namespace jp::layered {

struct Variant {
  bool whole_order_jampack = false;  // Jampack (with its search) on the whole order; else:
  SortKey sort = SortKey::kArea;
  LayerShape shape;
  // Above the full layers: false: the paper's incomplete layers, largest covered area lowest,
  // then the last mixed layer (Jampack takes whatever is still left); true: Jampack (the
  // stand-in for the paper's 3D corner block lists) takes everything above the full layers.
  bool jampack_rest = false;
  bool heavy_centre = false;
  // Every other full layer (in stacking order) built on the pallet turned a further 90 degrees,
  // so boxes straddle the joints below (kept only when it holds the same articles).
  bool cross_layers = false;
  bool centre_rest = false;  // incomplete and mixed layers centred on the deck, not at a corner
  // Layers laid over the deck and its allowed overhang ([-overhang, size + overhang)), not the
  // deck alone (the score's overhang term punishes any protrusion; more may fit).
  bool use_overhang = false;
  std::string Name() const;  // e.g. "area,turn0,whole,articles-as-given,layers,spread"
};

// Every variant the families in `params` allow, the paper's plain layering first, then (when
// asked) the whole-order Jampack, then the rest; deterministic. `overhang`: the pallet allows
// some (kLayeredUseOverhang doubles the variants only then).
std::vector<Variant> EnumerateVariants(const LayeredParams& params, bool overhang = false);

// Fewest pallets, then the highest mean score of the pallets, each scored in the sequence
// Optimize will give it.
struct PlanRank {
  std::size_t pallets = 0;
  double mean_score = 0;
  bool BetterThan(const PlanRank& o) const {
    return pallets < o.pallets || (pallets == o.pallets && mean_score > o.mean_score);
  }
};
PlanRank RankPlan(const Instance& instance, const std::vector<PackedBin>& pallets);

}  // namespace jp::layered
