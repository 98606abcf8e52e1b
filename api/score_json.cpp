#include "api/score_json.h"

#include <cmath>
#include <map>
#include <string>

#include "api/json_fields.h"

namespace jp::api {

using nlohmann::ordered_json;

namespace {

// Ratios are for reading: six decimals (as the competition's scorer prints them).
ordered_json Six(double v) { return JsonNumber(std::round(v * 1e6) / 1e6); }

// At most this many error messages per pallet; the counts per kind are always complete.
constexpr std::size_t kMaxErrorMessages = 20;

}  // namespace

ScoreConfig ScoreConfigFor(const Order& order) {
  ScoreConfig config;
  config.overhang.taper = 10 * TicksPerMm(order);
  return config;
}

PlanScore ScorePlan(const Order& order, const Solution& solution) {
  std::int64_t missing = 0;
  for (const Unpacked& u : solution.unpacked) missing += u.quantity;
  const ScoreConfig config = ScoreConfigFor(order);
  PlanScore out;
  double sum = 0;
  for (const PackedBin& bin : solution.bins) {
    out.pallets.push_back(ScorePallet(order.instance, bin, missing, config));
    sum += out.pallets.back().score;
  }
  out.mean = out.pallets.empty() ? 0 : sum / static_cast<double>(out.pallets.size());
  return out;
}

ordered_json PalletScoreToJson(const Order& order, const PalletScore& s) {
  const double tpu = order.ticks_per_unit;
  std::map<std::string, std::int64_t> kinds;
  ordered_json messages = ordered_json::array();
  for (const ScoreError& e : s.error_list) {
    ++kinds[e.kind];
    if (messages.size() < kMaxErrorMessages) messages.push_back(e.message);
  }
  ordered_json counts = ordered_json::object();
  for (const auto& [kind, n] : kinds) counts[kind] = n;
  return {{"score", Six(s.score)},
          {"right_stuff", Six(s.right_stuff)},
          {"boxes", s.boxes},
          {"errors", s.errors},
          {"missing", s.missing},
          {"overhang", {{"raw", Six(s.overhang_raw / tpu)}, {"value", Six(s.overhang)}}},
          {"volume_density", Six(s.volume_density)},
          {"overlap_fraction", Six(s.overlap_fraction)},
          {"connections_below",
           {{"raw", Six(s.connections_below_raw)}, {"value", Six(s.connections_below)}}},
          {"cog_inverse_relative_height", Six(s.cog_inverse_relative_height)},
          {"cog_relative_offset",
           {{"raw", Six(s.cog_relative_offset_raw)}, {"value", Six(s.cog_relative_offset)}}},
          {"height", Six(s.height / tpu)},
          {"weight", Six(s.weight)},
          {"cog", {Six(s.cog[0] / tpu), Six(s.cog[1] / tpu), Six(s.cog[2] / tpu)}},
          {"cog_offset", {Six(s.cog_offset[0]), Six(s.cog_offset[1])}},
          {"error_kinds", std::move(counts)},
          {"error_messages", std::move(messages)}};
}

ordered_json PlanScoreToJson(const PlanScore& score) {
  ordered_json pallets = ordered_json::array();
  for (const PalletScore& p : score.pallets) pallets.push_back(Six(p.score));
  return {{"mean", Six(score.mean)}, {"pallets", std::move(pallets)}};
}

}  // namespace jp::api
