// Property test of the stability levels (issue 8): random pallet orders (mixed cartons and
// MPV-like, 5-200 units, with pick classes, max_load, unstackable and unweighed items at random)
// through every planner at every level; every plan must pass the independent checker at its
// level, and, asserted here directly with this file's own code, account for every unit, keep
// the pick classes and never load a unit over its max_load or put anything on an unstackable
// unit. Deterministic: a failure names its seed and the command that reruns it alone, e.g.
//   JP_STABILITY_SEED=<seed> build/tests/core_tests
//     --gtest_filter='Levels/StabilityProperty.PlansKeepTheirLevel/equilibrium_g0_2_auto'
// CI runs kOrders orders per level and planner (equilibrium in 4 shards of a quarter each); the
// longer run (docs/benchmarks.md) is
//   JP_STABILITY_ORDERS=10000 build/tests/core_tests --gtest_filter='Levels/StabilityProperty.*'
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/check/checker.h"
#include "core/optimize.h"
#include "core/stability/mass.h"
#include "tests/core/random_orders.h"

namespace jp {
namespace {

using random_orders::MakePalletOrder;
using random_orders::PalletOrderSpec;
using random_orders::RandomOrder;
using random_orders::RandomPalletSpec;
using random_orders::StabilityLevelSpec;

constexpr std::uint64_t kFirstSeed = 80000;
constexpr int kOrders = 1000;  // per level and planner in CI
// Units per order: [kMinUnits, kMaxUnits], or a smaller bulk range (LevelCase::bulk_max_units).
constexpr std::int64_t kMinUnits = 5;
constexpr std::int64_t kMaxUnits = 200;

struct LevelCase {
  std::string name;  // the test's name: level, planner and shard
  StabilityLevelSpec level;
  Planner planner;
  // Upper end of the unit count for the bulk of the orders, and how often an order draws from
  // the full 5-200 instead (every full_every-th); equilibrium plans cost an LP per candidate and
  // the checker one per step, so its bulk is smaller.
  std::int64_t bulk_max_units;
  int full_every;
  // This test runs orders [shard * N / shards, (shard + 1) * N / shards) of the level and
  // planner's N, so that no single test comes near ctest's timeout.
  int shard = 0, shards = 1;
};

void PrintTo(const LevelCase& c, std::ostream* os) { *os << c.name; }

std::int64_t EnvInt(const char* name, std::int64_t fallback) {
  const char* s = std::getenv(name);
  return s == nullptr || *s == '\0' ? fallback : std::strtoll(s, nullptr, 10);
}

// --- This file's own rules, independent of the checker and the planners -----------------------

Box BoxOf(const Placement& p) { return BoxAt(p.position, p.size); }

// b's base rests on a's top (the boxes touch there with a footprint overlap).
Area RestArea(const Placement& below, const Placement& above) {
  const Box a = BoxOf(below), b = BoxOf(above);
  return a.hi.z == b.lo.z ? FootprintOverlap(a, b) : 0;
}

// Loads by the ratio method, the design's load path rule: from the top down, a unit passes its
// own mass plus what it carries to the units under its base, split by contact area.
std::vector<double> RatioMethodLoads(const PackedBin& bin, const std::vector<double>& masses) {
  const std::size_t n = bin.placements.size();
  std::vector<std::size_t> top_down(n);
  for (std::size_t i = 0; i < n; ++i) top_down[i] = i;
  std::sort(top_down.begin(), top_down.end(), [&](std::size_t a, std::size_t b) {
    return bin.placements[a].position.z > bin.placements[b].position.z;
  });
  std::vector<double> load(n, 0.0);
  for (std::size_t u : top_down) {
    const Placement& above = bin.placements[u];
    if (above.position.z == 0) continue;  // the floor takes it
    double area = 0;
    for (std::size_t v = 0; v < n; ++v) area += RestArea(bin.placements[v], above);
    if (area == 0) continue;
    const double total = masses[above.item] + load[u];
    for (std::size_t v = 0; v < n; ++v) {
      if (const Area a = RestArea(bin.placements[v], above); a > 0) load[v] += total * a / area;
    }
  }
  return load;
}

// Could the unit stand alone on an empty bin's floor at the order's level, clearly (with room to
// spare, so LP tolerances do not matter)? Planners must then have placed it.
bool SurelyPlaceableAlone(const Instance& in, const ItemType& it, double mass) {
  if (mass > in.bin().max_weight) return false;
  const StabilityOptions& st = in.options().stability;
  for (const Dims& d : AllowedOrientations(it)) {
    if (d[0] > in.bin().size[0] || d[1] > in.bin().size[1] || d[2] > in.bin().size[2]) continue;
    const Length narrow = std::min(d[0], d[1]);
    if (st.level >= StabilityLevel::kCom && 2 * (st.com_margin + 1) >= narrow) continue;
    if (st.level == StabilityLevel::kEquilibrium && st.lateral_g > 0) {
      // Sliding needs lateral_g < friction; tipping about a base edge lateral_g * h < width.
      if (st.lateral_g >= 0.99 * st.friction) continue;
      if (st.lateral_g * static_cast<double>(d[2]) >= 0.99 * static_cast<double>(narrow)) continue;
    }
    return true;
  }
  return false;
}

struct Tally {
  std::int64_t orders = 0, plans = 0, units = 0, unpacked = 0, bins = 0, stacked = 0;
  std::int64_t pick_pairs = 0, loaded_capped = 0, on_floor = 0, lp_solves = 0;
};

std::vector<std::vector<bool>> UnderClosure(const PackedBin& bin);

// Empty if the plan keeps every rule; otherwise what is wrong, one line each.
std::string DirectProblems(const Instance& in, const Solution& plan, Tally* tally) {
  std::string out;
  const std::vector<double> masses = StabilityMasses(in);
  const auto& items = in.items();
  // Every unit accounted for exactly once.
  std::vector<std::vector<int>> seen(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) seen[i].assign(items[i].quantity, 0);
  std::vector<std::int64_t> unpacked(items.size(), 0);
  for (const PackedBin& bin : plan.bins) {
    for (const Placement& p : bin.placements) {
      if (p.item < 0 || p.item >= static_cast<int>(items.size()) || p.unit < 0 ||
          p.unit >= items[p.item].quantity) {
        out += "  a placement names item " + std::to_string(p.item) + " unit " +
               std::to_string(p.unit) + ", not in the order\n";
        continue;
      }
      ++seen[p.item][p.unit];
    }
  }
  for (const Unpacked& u : plan.unpacked) {
    if (u.item >= 0 && u.item < static_cast<int>(items.size())) unpacked[u.item] += u.quantity;
    tally->unpacked += u.quantity;
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    std::int64_t placed = 0;
    for (int c : seen[i]) {
      placed += c;
      if (c > 1) out += "  sku " + items[i].sku + ": a unit placed " + std::to_string(c) + "x\n";
    }
    if (placed + unpacked[i] != items[i].quantity) {
      out += "  sku " + items[i].sku + ": " + std::to_string(placed) + " placed + " +
             std::to_string(unpacked[i]) + " unpacked != quantity " +
             std::to_string(items[i].quantity) + "\n";
    }
    if (unpacked[i] > 0 && SurelyPlaceableAlone(in, items[i], masses[i])) {
      out += "  sku " + items[i].sku + " stands alone on an empty pallet at this level, but " +
             std::to_string(unpacked[i]) + " units are unpacked\n";
    }
  }
  for (std::size_t b = 0; b < plan.bins.size(); ++b) {
    const PackedBin& bin = plan.bins[b];
    const std::vector<double> load = RatioMethodLoads(bin, masses);
    const std::vector<std::vector<bool>> under = UnderClosure(bin);
    const std::size_t n = bin.placements.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Placement& p = bin.placements[i];
      const ItemType& it = items[p.item];
      const std::string where = "  bin " + std::to_string(b) + " placement " + std::to_string(i);
      tally->on_floor += p.position.z == 0;
      tally->stacked += p.position.z > 0;
      if (std::isfinite(it.max_load)) {
        ++tally->loaded_capped;
        if (load[i] > it.max_load + 1e-6 * (1 + it.max_load)) {
          out += where + " (sku " + it.sku + ") carries " + std::to_string(load[i]) +
                 " kg, over its max_load " + std::to_string(it.max_load) + "\n";
        }
      }
      if (std::abs(load[i] - p.load) > 1e-6 * (1 + load[i])) {
        out += where + ": declared load " + std::to_string(p.load) + " kg, the ratio method " +
               std::to_string(load[i]) + "\n";
      }
      for (std::size_t j = 0; j < n; ++j) {
        if (i == j) continue;
        const Placement& q = bin.placements[j];
        const ItemType& jt = items[q.item];
        if (!it.stackable && RestArea(p, q) > 0) {
          out += where + " (sku " + it.sku + ") is unstackable but placement " + std::to_string(j) +
                 " rests on it\n";
        }
        // Pick classes: p two or more classes above q must come later and never under it,
        // directly or through the units between them.
        if (it.pick_class != 0 && jt.pick_class != 0 && it.pick_class >= jt.pick_class + 2) {
          ++tally->pick_pairs;
          if (p.sequence < q.sequence) {
            out += where + " (class " + std::to_string(it.pick_class) +
                   ") comes before placement " + std::to_string(j) + " (class " +
                   std::to_string(jt.pick_class) + ")\n";
          }
          if (under[j][i]) {
            out += where + " (class " + std::to_string(it.pick_class) + ") carries placement " +
                   std::to_string(j) + " (class " + std::to_string(jt.pick_class) + ")\n";
          }
        }
      }
    }
  }
  return out;
}

// under[j][i]: placement j rests on placement i, directly or through units between them.
std::vector<std::vector<bool>> UnderClosure(const PackedBin& bin) {
  const std::size_t n = bin.placements.size();
  std::vector<std::vector<bool>> under(n, std::vector<bool>(n, false));
  for (std::size_t j = 0; j < n; ++j) {
    std::vector<std::size_t> stack{j};
    while (!stack.empty()) {
      const std::size_t u = stack.back();
      stack.pop_back();
      for (std::size_t v = 0; v < n; ++v) {
        if (!under[j][v] && RestArea(bin.placements[v], bin.placements[u]) > 0) {
          under[j][v] = true;
          stack.push_back(v);
        }
      }
    }
  }
  return under;
}

// --- The test ----------------------------------------------------------------------------------

// Jampack's paper pass for most orders (the filter is the same in every pass); every 50th order
// runs the automatic search, bounded by the work budget so CI time stays predictable.
Params ParamsFor(Planner planner, int k) {
  Params params;
  params.planner = planner;
  params.jampack.search_orders = k % 50 == 0 ? -1 : 0;
  params.max_candidates = k % 50 == 0 ? 12 : 0;
  return params;
}

std::int64_t MaxUnitsFor(const LevelCase& c, int k) {
  return k % c.full_every == 0 ? kMaxUnits : c.bulk_max_units;
}

class StabilityProperty : public ::testing::TestWithParam<LevelCase> {};

// False after a failure was reported.
bool CheckOneOrder(const LevelCase& c, int k, Tally* tally) {
  const std::uint64_t seed = kFirstSeed + static_cast<std::uint64_t>(k);
  const PalletOrderSpec spec = RandomPalletSpec(seed, c.level, kMinUnits, MaxUnitsFor(c, k));
  const RandomOrder order = MakePalletOrder(seed, spec);
  const std::string rerun = "\n  rerun alone: JP_STABILITY_SEED=" + std::to_string(seed) +
                            " build/tests/core_tests --gtest_filter='Levels/StabilityProperty." +
                            "PlansKeepTheirLevel/" + c.name + "'";
  if (!order.valid) {
    ADD_FAILURE() << "generator made an invalid order: " << order.description << rerun;
    return false;
  }
  ++tally->orders;
  tally->units += order.instance.total_units();
  Result<Solution> plan = Optimize(order.instance, ParamsFor(c.planner, k));
  if (!plan.ok()) {
    ADD_FAILURE() << c.name << ": Optimize failed: " << plan.status().ToString() << "\n  "
                  << order.description << rerun;
    return false;
  }
  ++tally->plans;
  tally->bins += static_cast<std::int64_t>(plan->bins.size());
  tally->lp_solves += plan->stability_stats.lp_solves;
  std::string problems;
  const CheckReport report = CheckPlan(order.instance, *plan);
  for (std::size_t i = 0; i < report.violations.size() && i < 10; ++i) {
    problems += "  checker: " + report.violations[i] + "\n";
  }
  problems += DirectProblems(order.instance, *plan, tally);
  if (problems.empty()) return true;
  // At most 20 lines: the seed reruns the order for the rest.
  std::size_t cut = 0;
  for (int line = 0; line < 20 && cut != std::string::npos; ++line) {
    cut = problems.find('\n', cut == 0 ? 0 : cut + 1);
  }
  if (cut != std::string::npos && cut + 1 < problems.size()) {
    problems = problems.substr(0, cut + 1) + "  ...\n";
  }
  ADD_FAILURE() << c.name << " on " << order.description << "\n" << problems << rerun;
  return false;
}

TEST_P(StabilityProperty, PlansKeepTheirLevel) {
  const LevelCase& c = GetParam();
  Tally tally;
  if (const std::int64_t only = EnvInt("JP_STABILITY_SEED", 0); only != 0) {
    CheckOneOrder(c, static_cast<int>(only - static_cast<std::int64_t>(kFirstSeed)), &tally);
    return;
  }
  const int all_orders = static_cast<int>(EnvInt("JP_STABILITY_ORDERS", kOrders));
  const int first = static_cast<int>(static_cast<std::int64_t>(all_orders) * c.shard / c.shards);
  const int end =
      static_cast<int>(static_cast<std::int64_t>(all_orders) * (c.shard + 1) / c.shards);
  const int orders = end - first;
  const auto t0 = std::chrono::steady_clock::now();
  int failures = 0;
  for (int k = first; k < end && failures < 5; ++k) {
    if (!CheckOneOrder(c, k, &tally)) ++failures;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "[ stability ] %s: %lld orders, %lld units, %lld bins, %lld unpacked, %lld stacked / %lld "
      "on the floor, %lld capped units, %lld pick-class pairs, %lld LP solves, %.1f s\n",
      c.name.c_str(), static_cast<long long>(tally.orders), static_cast<long long>(tally.units),
      static_cast<long long>(tally.bins), static_cast<long long>(tally.unpacked),
      static_cast<long long>(tally.stacked), static_cast<long long>(tally.on_floor),
      static_cast<long long>(tally.loaded_capped), static_cast<long long>(tally.pick_pairs),
      static_cast<long long>(tally.lp_solves), seconds);
  // The orders must exercise the rules: stacks, capped units and pick-class pairs in numbers.
  if (failures == 0 && orders >= 100) {
    EXPECT_EQ(tally.plans, orders);
    EXPECT_GT(tally.stacked, tally.orders);
    EXPECT_GT(tally.loaded_capped, tally.orders);
    EXPECT_GT(tally.pick_pairs, tally.orders);
  }
}

// The direct checks must be able to fail: a hand-made two-unit stack that breaks each rule.
TEST(StabilityPropertyDirectChecks, CatchBrokenPlans) {
  auto problems = [](ItemType lower, ItemType upper, bool drop_upper) {
    InstanceBuilder builder;
    builder.SetBin({{10, 10, 10}}).AddItem(std::move(lower)).AddItem(std::move(upper));
    Result<Instance> in = std::move(builder).Build();
    EXPECT_TRUE(in.ok()) << in.status().ToString();
    Solution plan;
    PackedBin bin;
    bin.placements.push_back({0, 0, {0, 0, 0}, {10, 10, 5}, 0, 1.0, 5, 2.0});
    if (!drop_upper) bin.placements.push_back({1, 0, {0, 0, 5}, {10, 10, 5}, 1, 1.0, 5, 0.0});
    plan.bins.push_back(bin);
    Tally tally;
    return DirectProblems(*in, plan, &tally);
  };
  ItemType a{"A", {10, 10, 5}, 1, 3.0, Rotation::kNone};
  ItemType b{"B", {10, 10, 5}, 1, 2.0, Rotation::kNone};
  EXPECT_EQ(problems(a, b, false), "");
  ItemType capped = a;
  capped.max_load = 1.5;
  EXPECT_NE(problems(capped, b, false).find("over its max_load"), std::string::npos);
  ItemType flat = a;
  flat.stackable = false;
  EXPECT_NE(problems(flat, b, false).find("unstackable"), std::string::npos);
  ItemType late = a, early = b;
  late.pick_class = 3;
  early.pick_class = 1;
  const std::string wrong_way = problems(late, early, false);
  EXPECT_NE(wrong_way.find("comes before"), std::string::npos) << wrong_way;
  EXPECT_NE(wrong_way.find("carries placement"), std::string::npos) << wrong_way;
  late.pick_class = 2;  // consecutive classes may swap
  EXPECT_EQ(problems(late, early, false), "");
  EXPECT_NE(problems(a, b, true).find("0 placed + 0 unpacked != quantity 1"), std::string::npos);
}

// Bulk sizes: support and com take the whole 5-200 range for every order; equilibrium draws most
// orders from 5-60 units and every 10th (lateral_g 0.2: 20th) from 5-200, in 4 shards
// (docs/benchmarks.md: CI time; four load cases make lateral_g 0.2 the costliest).
std::vector<LevelCase> Cases() {
  struct Level {
    const char* name;
    StabilityLevelSpec spec;
    std::int64_t bulk_max_units;
    int full_every, shards;
  };
  const Level levels[] = {
      {"support", {StabilityLevel::kSupport, 0}, kMaxUnits, 1, 1},
      {"com", {StabilityLevel::kCom, 0}, kMaxUnits, 1, 1},
      {"equilibrium_g0", {StabilityLevel::kEquilibrium, 0}, 60, 10, 4},
      {"equilibrium_g0_2", {StabilityLevel::kEquilibrium, 0.2}, 60, 20, 4},
  };
  const std::pair<const char*, Planner> planners[] = {
      {"jampack", Planner::kJampack}, {"ep_ffd", Planner::kEpFfd}, {"auto", Planner::kAuto}};
  std::vector<LevelCase> cases;
  for (const Level& l : levels) {
    for (const auto& [planner_name, planner] : planners) {
      for (int shard = 0; shard < l.shards; ++shard) {
        std::string name = std::string(l.name) + "_" + planner_name;
        if (l.shards > 1)
          name += "_part" + std::to_string(shard + 1) + "of" + std::to_string(l.shards);
        cases.push_back({name, l.spec, planner, l.bulk_max_units, l.full_every, shard, l.shards});
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Levels, StabilityProperty, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<LevelCase>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace jp
