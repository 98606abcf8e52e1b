#include "api/simulation_json.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace jp::api {

namespace {

double Rounded(double v) { return std::round(v * 1000) / 1000; }

// {"moved": [sequence...], "max_displacement_mm", "max_rotation_deg"}
nlohmann::ordered_json Phase(const BinSimulation& bin, const std::vector<sim::Motion>& motions,
                             const std::vector<int>& moved) {
  nlohmann::ordered_json out;
  out["moved"] = nlohmann::ordered_json::array();
  for (int i : moved) out["moved"].push_back(bin.sequence[i]);
  double displacement = 0, rotation = 0;
  for (const sim::Motion& m : motions) {
    displacement = std::max(displacement, m.displacement_mm);
    rotation = std::max(rotation, m.rotation_deg);
  }
  out["max_displacement_mm"] = Rounded(displacement);
  out["max_rotation_deg"] = Rounded(rotation);
  return out;
}

}  // namespace

double MetresPerTick(const Order& order) {
  double metres_per_unit = 0.001;
  if (order.units == "cm") metres_per_unit = 0.01;
  if (order.units == "m") metres_per_unit = 1;
  if (order.units == "in") metres_per_unit = 0.0254;
  return metres_per_unit / order.ticks_per_unit;
}

Result<std::vector<BinSimulation>> SimulateBins(const Order& order, const Solution& solution,
                                                const sim::Settings& settings) {
  std::vector<BinSimulation> out;
  const double metres_per_tick = MetresPerTick(order);
  for (std::size_t b = 0; b < solution.bins.size(); ++b) {
    const PackedBin& bin = solution.bins[b];
    BinSimulation simulated;
    std::vector<const Placement*> in_sequence;  // as SceneOf orders its bodies
    for (const Placement& p : bin.placements) in_sequence.push_back(&p);
    std::stable_sort(
        in_sequence.begin(), in_sequence.end(),
        [](const Placement* l, const Placement* r) { return l->sequence < r->sequence; });
    for (const Placement* p : in_sequence) {
      simulated.sequence.push_back(p->sequence);
      simulated.item.push_back(p->item);
    }
    Result<sim::Report> report =
        sim::Simulate(sim::SceneOf(order.instance, bin, metres_per_tick), settings);
    if (!report.ok()) {
      return Status(report.status().code(),
                    "bin " + std::to_string(b) + ": " + report.status().message());
    }
    simulated.report = std::move(*report);
    out.push_back(std::move(simulated));
  }
  return out;
}

nlohmann::ordered_json SimulationToJson(const std::vector<BinSimulation>& bins,
                                        const sim::Settings& settings) {
  const bool shaken = settings.shake_g > 0;
  nlohmann::ordered_json out;
  out["settings"] = {{"shake_g", settings.shake_g},
                     {"moved_mm", settings.moved_mm},
                     {"moved_deg", settings.moved_deg}};
  std::size_t moved_settle = 0, moved_shake = 0;
  double simulated = 0, wall = 0;
  nlohmann::ordered_json bins_json = nlohmann::ordered_json::array();
  for (const BinSimulation& bin : bins) {
    const sim::Report& r = bin.report;
    moved_settle += r.moved_settle.size();
    moved_shake += r.moved_shake.size();
    simulated += r.simulated_seconds;
    wall += r.wall_seconds;
    nlohmann::ordered_json b;
    b["settle"] = Phase(bin, r.settle, r.moved_settle);
    b["shake"] = shaken ? Phase(bin, r.shake, r.moved_shake) : nlohmann::ordered_json(nullptr);
    b["units"] = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < r.settle.size(); ++i) {
      nlohmann::ordered_json u;
      u["sequence"] = bin.sequence[i];
      u["displacement_mm"] = Rounded(r.settle[i].displacement_mm);
      u["rotation_deg"] = Rounded(r.settle[i].rotation_deg);
      const bool has_shake = shaken && i < r.shake.size();
      u["shake_displacement_mm"] = has_shake
                                       ? nlohmann::ordered_json(Rounded(r.shake[i].displacement_mm))
                                       : nlohmann::ordered_json(nullptr);
      u["shake_rotation_deg"] = has_shake ? nlohmann::ordered_json(Rounded(r.shake[i].rotation_deg))
                                          : nlohmann::ordered_json(nullptr);
      b["units"].push_back(std::move(u));
    }
    bins_json.push_back(std::move(b));
  }
  out["moved_settle"] = moved_settle;
  out["moved_shake"] =
      shaken ? nlohmann::ordered_json(moved_shake) : nlohmann::ordered_json(nullptr);
  out["simulated_seconds"] = Rounded(simulated);
  out["wall_seconds"] = Rounded(wall);
  out["bins"] = std::move(bins_json);
  return out;
}

}  // namespace jp::api
