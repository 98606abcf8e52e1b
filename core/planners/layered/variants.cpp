#include "core/planners/layered/variants.h"

#include <utility>

#include "core/check/sequence.h"
#include "core/score/pallet_score.h"

namespace jp::layered {

std::string Variant::Name() const {
  if (whole_order_jampack) return "jampack-whole-order";
  std::string out = sort == SortKey::kArea      ? "area"
                    : sort == SortKey::kLongest ? "longest-side"
                                                : "weight";
  out += ",turn";
  out += std::to_string(90 * shape.pallet_turns);  // (not ",turn" + ...: GCC 12's -Wrestrict)
  out += shape.split == Split::kWhole    ? ",whole"
         : shape.split == Split::kHalves ? ",halves"
                                         : ",quarters";
  out += shape.turn_articles ? ",articles-turned" : ",articles-as-given";
  out += jampack_rest ? ",jampack-rest" : ",layers";
  if (heavy_centre) out += ",heavy-centre";
  if (cross_layers) out += ",cross-layers";
  if (centre_rest) out += ",centre-rest";
  out += shape.spread ? ",spread" : ",unspread";
  if (use_overhang) out += ",overhang";
  return out;
}

namespace {

std::vector<std::pair<bool, bool>> Pairs(const std::vector<bool>& a, const std::vector<bool>& b) {
  std::vector<std::pair<bool, bool>> out;
  for (bool x : a) {
    for (bool y : b) out.emplace_back(x, y);
  }
  return out;
}

}  // namespace

std::vector<Variant> EnumerateVariants(const LayeredParams& params, bool overhang) {
  const std::uint32_t f = params.variants;
  std::vector<SortKey> sorts;
  if (f & kLayeredSortArea) sorts.push_back(SortKey::kArea);
  if (f & kLayeredSortLongest) sorts.push_back(SortKey::kLongest);
  if (f & kLayeredSortWeight) sorts.push_back(SortKey::kWeight);
  if (sorts.empty()) sorts.push_back(SortKey::kArea);
  std::vector<int> turns{0};
  if (f & kLayeredRotatePallet) turns = {0, 1, 2, 3};
  std::vector<Split> splits{Split::kWhole};
  if (f & kLayeredSplitPallet) splits = {Split::kWhole, Split::kHalves, Split::kQuarters};
  std::vector<bool> no_yes{false, true}, no{false};
  const std::vector<bool>& turn_articles = f & kLayeredRotateArticles ? no_yes : no;
  const std::vector<bool>& jampack_rest = f & kLayeredJampackRest ? no_yes : no;
  const std::vector<bool>& heavy = f & kLayeredHeavyCentre ? no_yes : no;
  const std::vector<bool>& unspread = f & kLayeredUnspread ? no_yes : no;
  const std::vector<bool>& cross = f & kLayeredCrossLayers ? no_yes : no;
  const std::vector<bool>& centre_rest = f & kLayeredCentreRest ? no_yes : no;
  const std::vector<bool>& over = overhang && (f & kLayeredUseOverhang) ? no_yes : no;

  std::vector<Variant> out;
  for (Split split : splits) {
    for (int turn : turns) {
      for (bool turned : turn_articles) {
        for (SortKey sort : sorts) {
          for (bool rest : jampack_rest) {
            for (bool centre : heavy) {
              for (bool flat : unspread) {
                for (bool crossed : cross) {
                  for (const auto& [centred, beyond] : Pairs(centre_rest, over)) {
                    if (rest && centred) continue;  // no rest layers to centre
                    Variant v;
                    v.use_overhang = beyond;
                    v.sort = sort;
                    v.shape = {turn, split, turned, !flat};
                    v.jampack_rest = rest;
                    v.heavy_centre = centre;
                    v.cross_layers = crossed;
                    v.centre_rest = centred;
                    out.push_back(v);
                    if (out.size() == 1 && params.whole_order_jampack) {
                      Variant jampack;
                      jampack.whole_order_jampack = true;
                      out.push_back(jampack);
                    }
                  }
                }
              }
            }
          }
        }
      }
    }
  }
  return out;
}

PlanRank RankPlan(const Instance& instance, const std::vector<PackedBin>& pallets) {
  PlanRank rank;
  rank.pallets = pallets.size();
  double sum = 0;
  for (const PackedBin& p : pallets) {
    // Scored in the sequence the plan will have (Optimize's Finish): in strict mode the
    // placement order, else the placement planner's.
    PackedBin ordered;
    if (instance.strict_stability()) {
      ordered.placements = p.placements;
    } else {
      for (int k : PlacementOrder(p.placements)) ordered.placements.push_back(p.placements[k]);
    }
    for (int k = 0; k < static_cast<int>(ordered.placements.size()); ++k) {
      ordered.placements[k].sequence = k;
    }
    sum += ScorePallet(instance, ordered, 0).score;
  }
  rank.mean_score = pallets.empty() ? 0 : sum / static_cast<double>(pallets.size());
  return rank;
}

}  // namespace jp::layered
