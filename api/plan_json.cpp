// The plan document: PlanToJson writes it, ParsePlan reads it back for `jampacker check`.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include "api/json_fields.h"
#include "api/order_json.h"
#include "api/score_json.h"

namespace jp::api {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

using Permutation = std::array<int, 3>;
constexpr std::array<Permutation, 6> kPermutations = {
    {{0, 1, 2}, {1, 0, 2}, {0, 2, 1}, {2, 0, 1}, {1, 2, 0}, {2, 1, 0}}};

// Largest |position| in ticks a plan may state; far outside any bin, yet box arithmetic on it
// cannot overflow.
constexpr double kMaxPositionTicks = 1099511627776.0;  // 2^40
constexpr std::int64_t kMaxJsonInteger = std::int64_t{1} << 53;

// The plan is written as ordered_json so that keys come in the README's order.
ordered_json Number(double v) { return JsonNumber(v); }

// Ticks in the order's units: on the tick grid, so a reader's arithmetic on the plan's own
// numbers (decimal or rational) agrees with the checker's integer arithmetic.
ordered_json InUnits(const Order& order, const std::array<Length, 3>& ticks) {
  const double tpu = order.ticks_per_unit;
  return {Number(ticks[0] / tpu), Number(ticks[1] / tpu), Number(ticks[2] / tpu)};
}

// Ratios are for reading, not for recomputation: six decimals are plenty.
ordered_json Rounded(double v) { return Number(std::round(v * 1e6) / 1e6); }

// v rounded to a multiple of `step` (1 or a power of ten below it), as the double nearest that
// decimal (what reading it back gives); v as is when that is beyond double precision.
double RoundTo(double v, double step) {
  const double per_unit = std::round(1 / step);
  const double steps = std::round(v * per_unit);
  return std::isfinite(steps) && std::fabs(steps) < 1e15 ? steps / per_unit : v;
}

// A figure that may be undefined (NaN: null) or, for weights near the double range, overflow.
ordered_json NumberOrNull(double v) { return std::isfinite(v) ? Number(v) : ordered_json(nullptr); }

ordered_json ComMarginMm(const Order& order, double ticks) {
  return NumberOrNull(RoundTo(ticks / TicksPerMm(order), kPlanComMarginStepMm));
}

// The combined centre of gravity on the tick grid, in the order's units.
ordered_json CogInUnits(const Order& order, const std::array<double, 3>& ticks) {
  ordered_json out = ordered_json::array();
  for (double t : ticks)
    out.push_back(NumberOrNull(RoundTo(t, kPlanCogStepTicks) / order.ticks_per_unit));
  return out;
}

const char* LevelName(StabilityLevel level) {
  switch (level) {
    case StabilityLevel::kSupport: return "support";
    case StabilityLevel::kCom: return "com";
    case StabilityLevel::kEquilibrium: return "equilibrium";
  }
  return "support";
}

bool SameLength(double a, double b) {
  return std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b));
}

// The permutation p with placed[a] == given[p[a]] for every axis, if any.
template <typename T, typename U, typename Equal>
std::optional<Permutation> MatchAxes(const std::array<T, 3>& given, const std::array<U, 3>& placed,
                                     Equal equal) {
  for (const Permutation& p : kPermutations) {
    if (equal(placed[0], given[p[0]]) && equal(placed[1], given[p[1]]) &&
        equal(placed[2], given[p[2]])) {
      return p;
    }
  }
  return std::nullopt;
}

// (Item indices come from the core; .at() turns a bad one into an exception at the edge.)
ordered_json BinToJson(const Order& order, const Solution& s, std::size_t b,
                       const PalletScore* score) {
  const Instance& in = order.instance;
  std::vector<const Placement*> ordered;
  for (const Placement& p : s.bins[b].placements) ordered.push_back(&p);
  std::stable_sort(ordered.begin(), ordered.end(), [](const Placement* x, const Placement* y) {
    return x->sequence < y->sequence;
  });
  ordered_json placements = ordered_json::array();
  double weight = 0;
  for (const Placement* p : ordered) {
    const ItemType& item = in.items().at(p->item);
    weight += item.weight;
    placements.push_back(
        {{"sku", item.sku},
         {"unit", p->unit},
         {"position", InUnits(order, {p->position.x, p->position.y, p->position.z})},
         {"size", InUnits(order, p->size)},
         {"sequence", p->sequence},
         {"support", p->support},
         {"com_margin", ComMarginMm(order, p->com_margin)},
         {"load", NumberOrNull(RoundTo(p->load, kPlanLoadStepKg))}});
    if (item.shape && p->pose >= 0 && p->pose < static_cast<int>(item.shape->poses.size())) {
      // Irregular items: which pose of the voxel model (`size` is its voxel bounding box), its
      // rotation row-major, flat so that the placement stays on one line (json_print.h).
      const ShapePose& pose = item.shape->poses[p->pose];
      ordered_json rotation = ordered_json::array();
      for (double r : pose.rotation) rotation.push_back(Rounded(r));
      ordered_json& placed = placements.back();
      placed["pose"] = p->pose;
      placed["rotation"] = std::move(rotation);
      placed["voxels"] = pose.voxels;
      placed["rest_probability"] = Rounded(pose.probability);
    }
  }
  ordered_json out = {{"index", b},
                      {"size", InUnits(order, in.bin().size)},
                      {"utilization", Rounded(BinUtilization(s, b, in.bin().size))},
                      {"weight", Rounded(weight)},
                      {"cog", CogInUnits(order, s.bins[b].cog)}};
  // Pallets only: the palletizing score (api/score_json.h), before the long placement list.
  if (score) out["score"] = PalletScoreToJson(order, *score);
  out["placements"] = std::move(placements);
  return out;
}

// Reads one plan against one order; every method records its errors and returns what it could.
class PlanReader {
 public:
  PlanReader(const Order& order, ValidationErrors* errors)
      : order_(order), r_(errors, OrderLimits{}.max_errors) {
    const auto& items = order.instance.items();
    for (int i = 0; i < static_cast<int>(items.size()); ++i)
      lines_by_sku_[items[i].sku].push_back(i);
  }

  std::optional<Solution> Read(const json& plan) {
    Solution s;
    if (!plan.is_object()) {
      r_.Fail("", "must be a JSON object");
      return std::nullopt;
    }
    CheckHeader(plan);
    if (const json* bins = r_.Member(plan, "bins", "/bins", true)) {
      if (bins->is_array()) {
        for (std::size_t b = 0; b < bins->size(); ++b) s.bins.push_back(ReadBin((*bins)[b], b));
      } else {
        r_.Fail("/bins", "must be an array");
      }
    }
    if (const json* unpacked = r_.Member(plan, "unpacked", "/unpacked", true)) {
      if (unpacked->is_array()) {
        for (std::size_t i = 0; i < unpacked->size(); ++i) {
          if (auto u = ReadUnpacked((*unpacked)[i], "/unpacked/" + std::to_string(i))) {
            s.unpacked.push_back(*u);
          }
        }
      } else {
        r_.Fail("/unpacked", "must be an array");
      }
    }
    if (const json* stats = r_.Member(plan, "stats", "/stats", true);
        stats && r_.Object(*stats, "/stats")) {
      if (const json* v =
              r_.Member(*stats, "volume_lower_bound", "/stats/volume_lower_bound", true)) {
        if (auto n = r_.Integer(*v, "/stats/volume_lower_bound", -kMaxJsonInteger, kMaxJsonInteger,
                                "must be an integer")) {
          s.volume_lower_bound = *n;
        }
      }
      if (const json* v =
              r_.Member(*stats, "top_down_buildable", "/stats/top_down_buildable", true)) {
        if (auto b = r_.Bool(*v, "/stats/top_down_buildable")) s.top_down_buildable = *b;
      }
    }
    ReadStability(plan, s.stability_stats);
    if (r_.failed()) {
      r_.Finish();
      return std::nullopt;
    }
    return s;
  }

 private:
  // A plan written for another order (or in other units) cannot be checked against this one.
  void CheckHeader(const json& plan) {
    if (const json* v = r_.Member(plan, "units", "/units", false)) {
      auto units = r_.String(*v, "/units");
      if (units && *units != order_.units) {
        r_.Fail("/units", "is \"" + Excerpt(*units) + "\" but the order's units are \"" +
                              order_.units + "\"");
      }
    }
    if (const json* v = r_.Member(plan, "order_id", "/order_id", false)) {
      auto id = r_.String(*v, "/order_id");
      if (id && *id != order_.order_id) {
        // Quoted in part: a plan file's order_id has no length limit.
        r_.Fail("/order_id", "is \"" + Excerpt(*id) + "\" but the order's order_id is \"" +
                                 Excerpt(order_.order_id) + "\"");
      }
    }
  }

  // The plan-wide stability report (absent in plans written before issue 8). Its level must be
  // the order's: a plan made for another level was made for another order.
  void ReadStability(const json& plan, StabilityStats& stats) {
    const json* v = r_.Member(plan, "stability", "/stability", false);
    if (!v || !r_.Object(*v, "/stability")) return;
    if (const json* f = r_.Member(*v, "level", "/stability/level", false)) {
      const char* asked = LevelName(order_.instance.options().stability.level);
      auto level = r_.String(*f, "/stability/level");
      if (level && *level != asked) {
        r_.Fail("/stability/level",
                "is \"" + Excerpt(*level) + "\" but the order asks for \"" + asked + "\"");
      }
    }
    if (const json* f = r_.Member(*v, "lp_solves", "/stability/lp_solves", false)) {
      if (auto n = r_.Integer(*f, "/stability/lp_solves", 0, kMaxJsonInteger,
                              "must be an integer >= 0")) {
        stats.lp_solves = *n;
      }
    }
    if (const json* f = r_.Member(*v, "lp_ms", "/stability/lp_ms", false)) {
      if (auto ms = r_.Number(*f, "/stability/lp_ms")) stats.lp_seconds = *ms / 1000;
    }
  }

  PackedBin ReadBin(const json& v, std::size_t b) {
    PackedBin bin;
    const std::string at = "/bins/" + std::to_string(b);
    if (!r_.Object(v, at)) return bin;
    if (const json* index = r_.Member(v, "index", at + "/index", false)) {
      auto n = r_.Integer(*index, at + "/index", -kMaxJsonInteger, kMaxJsonInteger,
                          "must be an integer");
      if (n && *n != static_cast<std::int64_t>(b)) {
        r_.Fail(at + "/index",
                "must equal the bin's position in /bins (" + std::to_string(b) + ")");
      }
    }
    if (const json* size = r_.Member(v, "size", at + "/size", false)) {
      // The bin as used (on the grid) or, in plans written before sizes were, as given.
      auto stated = r_.Triple(*size, at + "/size");
      const Dims& used = order_.instance.bin().size;
      auto grid = [&](double v, Length t) { return SameLength(v, t / order_.ticks_per_unit); };
      if (stated &&
          !(grid((*stated)[0], used[0]) && grid((*stated)[1], used[1]) &&
            grid((*stated)[2], used[2])) &&
          !(SameLength((*stated)[0], order_.bin_size[0]) &&
            SameLength((*stated)[1], order_.bin_size[1]) &&
            SameLength((*stated)[2], order_.bin_size[2]))) {
        r_.Fail(at + "/size", "does not match the order's bin size");
      }
    }
    if (auto cog = DeclaredCog(v, at)) bin.cog = *cog;
    const json* placements = r_.Member(v, "placements", at + "/placements", true);
    if (!placements) return bin;
    if (!placements->is_array()) {
      r_.Fail(at + "/placements", "must be an array");
      return bin;
    }
    for (std::size_t k = 0; k < placements->size(); ++k) {
      if (auto p = ReadPlacement((*placements)[k], at + "/placements/" + std::to_string(k))) {
        bin.placements.push_back(*p);
      }
    }
    return bin;
  }

  std::optional<Placement> ReadPlacement(const json& v, const std::string& at) {
    if (!r_.Object(v, at)) return std::nullopt;
    Placement p;
    bool ok = true;
    auto need = [&](const char* key) {
      const json* f = r_.Member(v, key, at + "/" + key, true);
      ok = ok && f != nullptr;
      return f;
    };
    const json* sku = need("sku");
    const json* unit = need("unit");
    const json* position = need("position");
    const json* size = need("size");
    const json* sequence = need("sequence");
    const json* support = need("support");
    if (unit) {
      auto n =
          r_.Integer(*unit, at + "/unit", -kMaxJsonInteger, kMaxJsonInteger, "must be an integer");
      ok = ok && n.has_value();
      if (n) p.unit = *n;
    }
    if (sequence) {
      auto n = r_.Integer(*sequence, at + "/sequence", std::numeric_limits<int>::min(),
                          std::numeric_limits<int>::max(), "must be an integer");
      ok = ok && n.has_value();
      if (n) p.sequence = static_cast<int>(*n);
    }
    if (support) {
      auto d = r_.Number(*support, at + "/support");
      ok = ok && d.has_value();
      if (d) p.support = *d;
    }
    std::optional<double> margin = Declared(v, "com_margin", at, TicksPerMm(order_));
    std::optional<double> load = Declared(v, "load", at, 1);
    ok = ok && margin && load;
    if (margin) p.com_margin = *margin;
    if (load) p.load = *load;
    if (position) {
      auto pos = r_.Triple(*position, at + "/position");
      std::array<Length, 3> ticks{};
      bool on_grid = pos && OnGrid(*pos, at + "/position", ticks);
      ok = ok && on_grid;
      p.position = {ticks[0], ticks[1], ticks[2]};
    }
    std::optional<std::array<double, 3>> placed_size;
    if (size) placed_size = r_.Triple(*size, at + "/size");
    ok = ok && placed_size.has_value();
    std::optional<std::string> name;
    if (sku) name = r_.String(*sku, at + "/sku");
    if (!ok || !name) return std::nullopt;

    std::optional<int> item = PlacedItem(*name, *placed_size, at);
    if (!item) return std::nullopt;
    p.item = *item;
    if (const json* pose = r_.Member(v, "pose", at + "/pose", false)) {
      auto n = r_.Integer(*pose, at + "/pose", 0, std::numeric_limits<int>::max(),
                          "must be an integer >= 0");
      if (!n) return std::nullopt;
      p.pose = static_cast<int>(*n);
    }
    if (auto perm = MatchLine(p.item, *placed_size)) {
      const Dims& t = order_.instance.items()[p.item].size;
      p.size = {t[(*perm)[0]], t[(*perm)[1]], t[(*perm)[2]]};
    } else if (!OnGrid(*placed_size, at + "/size", p.size)) {
      // Not the item in any orientation and not expressible in ticks.
      return std::nullopt;
    }
    return p;
  }

  // A stability figure the plan may declare, times `scale` (to ticks): NaN when absent or null
  // ("not declared"); nullopt (and an error) when it is not a number.
  std::optional<double> Declared(const json& object, const char* key, const std::string& at,
                                 double scale) {
    const json* f = r_.Member(object, key, at + "/" + key, false);
    if (!f || f->is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!f->is_number()) {
      r_.Fail(at + "/" + key, "must be a number or null");
      return std::nullopt;
    }
    auto n = r_.Number(*f, at + "/" + key);
    if (!n) return std::nullopt;
    return *n * scale;
  }

  // A bin's declared cog, ticks; NaN components where it (or the component) is absent or null.
  std::optional<std::array<double, 3>> DeclaredCog(const json& bin, const std::string& at) {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    std::array<double, 3> out{kNaN, kNaN, kNaN};
    const json* f = r_.Member(bin, "cog", at + "/cog", false);
    if (!f || f->is_null()) return out;
    if (!f->is_array() || f->size() != 3) {
      r_.Fail(at + "/cog", "must be an array of 3 numbers (or nulls)");
      return std::nullopt;
    }
    for (int a = 0; a < 3; ++a) {
      auto c = Declared(*f, a, at + "/cog", order_.ticks_per_unit);
      if (!c) return std::nullopt;
      out[a] = *c;
    }
    return out;
  }
  std::optional<double> Declared(const json& array, int a, const std::string& at, double scale) {
    const json& f = array[a];
    const std::string component = at + "/" + std::to_string(a);
    if (f.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!f.is_number()) {
      r_.Fail(component, "must be a number or null");
      return std::nullopt;
    }
    auto n = r_.Number(f, component);
    if (!n) return std::nullopt;
    return *n * scale;
  }

  // The line with this sku whose size matches in some orientation; the sku's only line otherwise
  // (CheckPlan then reports the wrong size).
  std::optional<int> PlacedItem(const std::string& sku, const std::array<double, 3>& size,
                                const std::string& at) {
    auto lines = lines_by_sku_.find(sku);
    if (lines == lines_by_sku_.end()) {
      r_.Fail(at + "/sku", "no item line of the order has this sku");
      return std::nullopt;
    }
    for (int i : lines->second) {
      if (MatchLine(i, size)) return i;
    }
    if (lines->second.size() == 1) return lines->second.front();
    r_.Fail(at + "/size", "matches none of the item lines with sku \"" + Excerpt(sku) + "\"");
    return std::nullopt;
  }

  std::optional<Unpacked> ReadUnpacked(const json& v, const std::string& at) {
    if (!r_.Object(v, at)) return std::nullopt;
    Unpacked u;
    bool ok = true;
    const json* sku = r_.Member(v, "sku", at + "/sku", true);
    const json* quantity = r_.Member(v, "quantity", at + "/quantity", true);
    ok = sku && quantity;
    if (quantity) {
      auto n = r_.Integer(*quantity, at + "/quantity", -kMaxJsonInteger, kMaxJsonInteger,
                          "must be an integer");
      ok = ok && n.has_value();
      if (n) u.quantity = *n;
    }
    if (const json* reason = r_.Member(v, "reason", at + "/reason", false)) {
      auto s = r_.String(*reason, at + "/reason");
      ok = ok && s.has_value();
      if (s) u.reason = *s;
    }
    std::optional<std::array<double, 3>> size;
    if (const json* f = r_.Member(v, "size", at + "/size", false)) {
      size = r_.Triple(*f, at + "/size");
      ok = ok && size.has_value();
    }
    std::optional<std::string> name;
    if (sku) name = r_.String(*sku, at + "/sku");
    if (!ok || !name) return std::nullopt;

    auto lines = lines_by_sku_.find(*name);
    if (lines == lines_by_sku_.end()) {
      r_.Fail(at + "/sku", "no item line of the order has this sku");
      return std::nullopt;
    }
    if (!size) {
      if (lines->second.size() > 1) {
        r_.Fail(at + "/size",
                "is required: several item lines have sku \"" + Excerpt(*name) + "\"");
        return std::nullopt;
      }
      u.item = lines->second.front();
      return u;
    }
    for (int i : lines->second) {
      if (MatchLine(i, *size)) {
        u.item = i;
        return u;
      }
    }
    r_.Fail(at + "/size", "matches none of the item lines with sku \"" + Excerpt(*name) + "\"");
    return std::nullopt;
  }

  // How `size` turns item line `i`: as the line's size on the tick grid (what plans state), or
  // as given (plans written before 6a stated exact sizes). Lines that share a sku differ on the
  // grid (ParseOrder), so at most one line matches.
  std::optional<Permutation> MatchLine(int i, const std::array<double, 3>& size) const {
    const double tpu = order_.ticks_per_unit;
    auto on_grid = [tpu](double stated, Length ticks) { return SameLength(stated * tpu, ticks); };
    if (auto perm = MatchAxes(order_.instance.items()[i].size, size, on_grid)) return perm;
    return MatchAxes(order_.item_sizes[i], size, SameLength);
  }

  // Converts user units to ticks; each component must lie on the order's tick grid.
  bool OnGrid(const std::array<double, 3>& v, const std::string& at, std::array<Length, 3>& out) {
    const double tpu = order_.ticks_per_unit;
    bool ok = true;
    for (int a = 0; a < 3; ++a) {
      double t = v[a] * tpu;
      double whole = std::round(t);
      if (std::fabs(whole) > kMaxPositionTicks) {
        r_.Fail(at + "/" + std::to_string(a), "is too far from the origin");
        ok = false;
      } else if (std::fabs(t - whole) >= 1e-6) {
        r_.Fail(at + "/" + std::to_string(a), "must be a multiple of the order's tick (" +
                                                  FormatNumber(1 / tpu) + " " + order_.units + ")");
        ok = false;
      } else {
        out[a] = static_cast<Length>(whole);
      }
    }
    return ok;
  }

  const Order& order_;
  FieldReader r_;
  std::map<std::string, std::vector<int>> lines_by_sku_;
};

}  // namespace

ordered_json PlanToJson(const Order& order, const Solution& solution, Planner planner,
                        double elapsed_ms) {
  const Instance& in = order.instance;
  ordered_json bins = ordered_json::array();
  std::int64_t placed = 0;
  std::optional<PlanScore> score;
  if (in.bin().is_pallet()) score = ScorePlan(order, solution);
  for (std::size_t b = 0; b < solution.bins.size(); ++b) {
    bins.push_back(BinToJson(order, solution, b, score ? &score->pallets[b] : nullptr));
    placed += static_cast<std::int64_t>(solution.bins[b].placements.size());
  }
  ordered_json unpacked = ordered_json::array();
  for (const Unpacked& u : solution.unpacked) {
    unpacked.push_back({{"sku", in.items().at(u.item).sku},
                        {"size", InUnits(order, in.items().at(u.item).size)},
                        {"quantity", u.quantity},
                        {"reason", u.reason}});
  }
  ordered_json stats = {{"bins", solution.bins.size()},
                        {"units", in.total_units()},
                        {"placed", placed},
                        {"utilization", Rounded(TotalUtilization(solution, in.bin().size))},
                        {"volume_lower_bound", solution.volume_lower_bound},
                        {"top_down_buildable", solution.top_down_buildable},
                        {"elapsed_ms", JsonNumber(std::round(elapsed_ms * 1000) / 1000)}};
  if (score) stats["score"] = PlanScoreToJson(*score);
  if (!solution.variant.empty()) stats["variant"] = solution.variant;  // layered: the winner
  if (planner == Planner::kQuasiOnline) {
    const DecisionStats& d = solution.decision_stats;
    auto ms = [](double v) { return JsonNumber(std::round(v * 1000) / 1000); };
    stats["quasi_online"] = {
        {"decisions", d.decisions},
        {"fallbacks", d.fallbacks},
        {"planner_calls", d.planner_calls},
        {"mean_decision_ms", ms(d.decisions > 0 ? d.total_ms / d.decisions : 0)},
        {"max_decision_ms", ms(d.max_ms)}};
  }
  const StabilityOptions& st = in.options().stability;
  ordered_json stability = {
      {"level", LevelName(st.level)},
      {"com_margin", Rounded(static_cast<double>(st.com_margin) / TicksPerMm(order))},
      {"friction", Number(st.friction)},
      {"lateral_g", Number(st.lateral_g)},
      {"lp_solves", solution.stability_stats.lp_solves},
      {"lp_ms", JsonNumber(std::round(solution.stability_stats.lp_seconds * 1e6) / 1000)}};
  return {{"planner", PlannerName(planner)},
          {"order_id", order.order_id},
          {"units", order.units},
          {"bins", std::move(bins)},
          {"unpacked", std::move(unpacked)},
          {"stats", std::move(stats)},
          {"stability", std::move(stability)}};
}

std::optional<Solution> ParsePlan(const Order& order, const json& plan, ValidationErrors* errors) {
  ValidationErrors local;
  ValidationErrors& errs = errors ? *errors : local;
  errs = {};
  return PlanReader(order, &errs).Read(plan);
}

}  // namespace jp::api
