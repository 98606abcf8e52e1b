// The VMAC as-planned score (core/score/pallet_score.h) of a plan's pallets, and its JSON: the
// per-bin `score` and `stats.score` of the plan report (README "Plan"), and `jampacker score`.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/order_json.h"
#include "core/score/pallet_score.h"

namespace jp::api {

// Config1 on the order's tick grid: the overhang taper is 10 mm.
ScoreConfig ScoreConfigFor(const Order& order);

// Every pallet of a plan scored on its own, and their mean. Each pallet's `missing` is the
// number of units the plan leaves off every pallet (its unpacked units): with one pallet that
// is the competition's definition; with several, a unit on another pallet is not missing
// (docs/palletizing-score.md).
struct PlanScore {
  std::vector<PalletScore> pallets;
  double mean = 0;
};
PlanScore ScorePlan(const Order& order, const Solution& solution);

// One pallet's score: the score and every term; lengths in the order's units, weight in kg,
// ratios rounded to 6 decimals; errors as counts per kind and their first messages.
nlohmann::ordered_json PalletScoreToJson(const Order& order, const PalletScore& score);
// {"mean": ..., "pallets": [score, ...]} with each pallet's score alone (stats.score).
nlohmann::ordered_json PlanScoreToJson(const PlanScore& score);

}  // namespace jp::api
