#include "service/cli/cli_score.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "api/json_text.h"
#include "api/order_json.h"
#include "api/score_json.h"
#include "api/vmac_xml.h"
#include "core/score/pallet_score.h"
#include "service/cli/cli_common.h"

namespace jp::cli {

namespace {

constexpr const char* kUsage =
    "usage: jampacker score ORDER PACKLIST [--json]\n"
    "\n"
    "Scores every pallet of PACKLIST against ORDER with the VMAC competition's \"as planned\"\n"
    "score (Config1; docs/palletizing-score.md) and prints every term per pallet and the mean.\n"
    "ORDER is a VMAC order.xml or a JSON order; PACKLIST a VMAC packlist.xml (any tool's) or a\n"
    "plan as `jampacker pack` writes it (each recognised by content). Either may be - for\n"
    "standard input.\n"
    "\n"
    "  --json   print the scores as one JSON document instead of text\n"
    "\n"
    "Each pallet's `missing` counts the ordered boxes on no pallet of PACKLIST. The competition's\n"
    "scorer reads only the first pallet (all other boxes missing): that figure is printed too.\n"
    "\n"
    "Exit codes: 0 scored, 2 bad arguments or an unreadable or invalid order or pack list.\n";

std::string Fixed(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

void PrintPallet(const api::Order& order, std::size_t index, const PalletScore& s) {
  const double tpu = order.ticks_per_unit;
  const std::string& u = order.units;
  std::cout << "pallet " << index + 1 << ": score " << Fixed(s.score) << "\n"
            << "  right_stuff                  " << Fixed(s.right_stuff) << "  (" << s.boxes
            << " boxes, " << s.errors << " errors, " << s.missing << " missing)\n"
            << "  overhang                     " << Fixed(s.overhang_raw / tpu) << " " << u
            << " -> " << Fixed(s.overhang) << "\n"
            << "  volume_density               " << Fixed(s.volume_density) << "\n"
            << "  overlap_fraction             " << Fixed(s.overlap_fraction) << "\n"
            << "  connections_below            " << Fixed(s.connections_below_raw) << " -> "
            << Fixed(s.connections_below) << "\n"
            << "  cog_inverse_relative_height  " << Fixed(s.cog_inverse_relative_height) << "\n"
            << "  cog_relative_offset          " << Fixed(s.cog_relative_offset_raw) << " -> "
            << Fixed(s.cog_relative_offset) << "\n"
            << "  height " << Fixed(s.height / tpu) << " " << u << ", weight " << Fixed(s.weight)
            << " kg, cog [" << Fixed(s.cog[0] / tpu) << ", " << Fixed(s.cog[1] / tpu) << ", "
            << Fixed(s.cog[2] / tpu) << "] " << u << ", cog offset [" << Fixed(s.cog_offset[0])
            << ", " << Fixed(s.cog_offset[1]) << "]\n";
  for (const ScoreError& e : s.error_list) {
    std::cout << "  error " << e.kind << ": " << e.message << "\n";
  }
}

}  // namespace

int RunScore(const std::vector<std::string>& args) {
  Result<Arguments> parsed = ParseArguments(args, {}, {"--json"});
  if (!parsed.ok()) return UsageError("score: " + parsed.status().message(), kUsage);
  if (parsed->help) {
    std::cout << kUsage;
    return kExitOk;
  }
  if (parsed->positional.size() != 2) {
    return UsageError("score: expected ORDER and PACKLIST", kUsage);
  }
  const bool as_json = parsed->flags.count("--json") > 0;
  const std::string& order_path = parsed->positional[0];
  const std::string& list_path = parsed->positional[1];
  if (order_path == "-" && list_path == "-") {
    return UsageError("score: only one of ORDER and PACKLIST can be standard input", kUsage);
  }
  std::optional<api::Order> order = LoadOrder(order_path);
  if (!order) return kExitBadInput;
  Result<std::string> list_text = ReadInput(list_path);
  if (!list_text.ok()) {
    std::cerr << "error: " << list_text.status().message() << "\n";
    return kExitBadInput;
  }

  // The pallets to score, as placements of `scored`'s instance.
  api::Order scored;
  std::vector<PackedBin> pallets;
  std::vector<std::int64_t> foreign;
  api::ValidationErrors errors;
  if (api::LooksLikeXml(*list_text)) {
    std::optional<api::VmacPackListRead> read = api::ReadVmacPackList(*order, *list_text, &errors);
    if (!read) {
      PrintErrors(DisplayName(list_path), errors);
      return kExitBadInput;
    }
    scored = std::move(read->order);
    pallets = std::move(read->pallets);
    foreign = std::move(read->unknown);
  } else {
    std::optional<nlohmann::json> doc =
        api::ParseJsonText(*list_text, api::OrderLimits{}.max_depth, &errors);
    std::optional<Solution> plan;
    if (doc) plan = api::ParsePlan(*order, *doc, &errors);
    if (!plan) {
      PrintErrors(DisplayName(list_path), errors);
      return kExitBadInput;
    }
    scored = std::move(*order);
    pallets = std::move(plan->bins);
    foreign.assign(pallets.size(), 0);
  }
  if (pallets.empty()) {
    std::cerr << "error: " << DisplayName(list_path) << ": holds no pallet to score\n";
    return kExitBadInput;
  }

  const std::int64_t ordered = scored.instance.total_units();
  std::int64_t listed = 0;  // ordered boxes on some pallet (copies beyond a line's quantity not)
  std::vector<std::int64_t> per_item(scored.instance.items().size(), 0);
  for (const PackedBin& p : pallets) {
    for (const Placement& pl : p.placements) {
      if (per_item[pl.item]++ < scored.instance.items()[pl.item].quantity) ++listed;
    }
  }
  const ScoreConfig config = api::ScoreConfigFor(scored);
  std::vector<PalletScore> scores;
  double sum = 0;
  for (std::size_t b = 0; b < pallets.size(); ++b) {
    scores.push_back(
        ScorePackList(scored.instance, pallets[b], ordered - listed, foreign[b], config));
    sum += scores.back().score;
  }
  const double mean = sum / static_cast<double>(scores.size());
  // The competition's figure: the first pallet alone, every ordered box not on it missing.
  std::int64_t on_first = 0;
  std::fill(per_item.begin(), per_item.end(), 0);
  for (const Placement& pl : pallets[0].placements) {
    if (per_item[pl.item]++ < scored.instance.items()[pl.item].quantity) ++on_first;
  }
  const PalletScore first =
      ScorePackList(scored.instance, pallets[0], ordered - on_first, foreign[0], config);

  if (as_json) {
    nlohmann::ordered_json out = {{"mean", nullptr}, {"pallets", nlohmann::ordered_json::array()}};
    for (const PalletScore& s : scores) out["pallets"].push_back(api::PalletScoreToJson(scored, s));
    out["mean"] = std::round(mean * 1e6) / 1e6;
    out["first_pallet_score"] = std::round(first.score * 1e6) / 1e6;
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }
  for (std::size_t b = 0; b < scores.size(); ++b) PrintPallet(scored, b, scores[b]);
  std::cout << "mean over " << scores.size() << (scores.size() == 1 ? " pallet: " : " pallets: ")
            << Fixed(mean) << "\n"
            << "first pallet as the competition scores it (other boxes missing): "
            << Fixed(first.score) << "\n";
  return kExitOk;
}

}  // namespace jp::cli
