// The physics verdict of a plan (sim/simulate.h) for the api: each bin of a solution simulated
// as a scene on the order's tick grid, and the plan's "simulation" member.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "api/order_json.h"
#include "core/model/solution.h"
#include "core/model/status.h"
#include "sim/simulate.h"

namespace jp::api {

// Metres per tick of the order's grid: the unit ("mm", "cm", "m", "in") over ticks_per_unit.
double MetresPerTick(const Order& order);

// One bin as simulated: its placements in sequence order (the scene's bodies) and the report.
struct BinSimulation {
  std::vector<int> sequence;  // per body, the placement's `sequence`
  std::vector<int> item;      // per body, the placement's item type
  sim::Report report;
};

// Every bin of `solution`, in order; Simulate's errors (kInvalidArgument, e.g. a bin of more
// than sim::kMaxBodies units) name the bin.
Result<std::vector<BinSimulation>> SimulateBins(const Order& order, const Solution& solution,
                                                const sim::Settings& settings);

// {"settings": {"shake_g", "moved_mm", "moved_deg"}, "moved_settle": N, "moved_shake": N or
//  null, "simulated_seconds", "wall_seconds", "bins": [{"settle": {"moved": [sequence...],
//  "max_displacement_mm", "max_rotation_deg"}, "shake": {...} or null, "units": [{"sequence",
//  "displacement_mm", "rotation_deg", "shake_displacement_mm", "shake_rotation_deg"}]}]}
// Figures in mm and degrees, rounded to 0.001; shake figures null when shake_g is 0.
nlohmann::ordered_json SimulationToJson(const std::vector<BinSimulation>& bins,
                                        const sim::Settings& settings);

}  // namespace jp::api
