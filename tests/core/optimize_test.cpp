// Optimize's shared parameters: time budget (elapsed asserted), work budget, threads,
// new_solution.
#include "core/optimize.h"

#include <gtest/gtest.h>

#include <chrono>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <numeric>

#include "core/check/checker.h"
#include "core/check/sequence.h"
#include "core/planners/online.h"
#include "core/planners/registry.h"
#include "core/stability/equilibrium.h"
#include "core/stability/load_path.h"
#include "core/stability/mass.h"
#include "core/stability/stability_model.h"
#include "plan_compare.h"
#include "planners/pallet_orders.h"
#include "random_orders.h"

namespace jp {
namespace {

using Clock = std::chrono::steady_clock;

// 400 cubes of edge 6 in a 10^3 bin: one per bin, while the volume bound says 87, so Jampack's
// order search never reaches the bound and runs until its work or time budget ends.
Instance OnePerBin() {
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}});
  b.AddItem({"cube", {6, 6, 6}, 400, 0, Rotation::kAny});
  b.SetOptions({.min_support = 0.0});
  return std::move(b).Build().value();
}

Instance Random(std::uint64_t seed, std::int64_t units) {
  random_orders::RandomOrder order = random_orders::MakeRandomOrder(seed, {.max_units = units});
  EXPECT_TRUE(order.valid) << order.description;
  return std::move(order.instance);
}

// Slack for a loaded 2-core machine: generous, since only "returns soon after" is the claim.
constexpr auto kSlack = std::chrono::milliseconds(1500);

TEST(TimeBudget, TheBestPlanSoFarComesBackWhenItRunsOut) {
  const Instance in = OnePerBin();
  for (Planner planner : {Planner::kJampack, Planner::kAuto}) {
    Params params{.planner = planner, .time_budget = std::chrono::milliseconds(200)};
    params.jampack.search_orders = 1'000'000'000;  // time, not work, ends this search
    const Clock::time_point start = Clock::now();
    Result<Solution> s = Optimize(in, params);
    const auto elapsed = Clock::now() - start;
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    EXPECT_LT(elapsed, params.time_budget + kSlack);
    EXPECT_GE(elapsed, params.time_budget);  // it did search until the budget ran out
    EXPECT_TRUE(CheckPlan(in, *s).ok());
    EXPECT_EQ(s->bins.size(), 400u);
  }
}

TEST(TimeBudget, RandomOrdersUnderABudgetGiveValidPlansInTime) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Instance in = Random(seed, 400);
    Params params{.planner = Planner::kAuto, .time_budget = std::chrono::milliseconds(200)};
    params.jampack.search_orders = 1'000'000'000;
    const Clock::time_point start = Clock::now();
    Result<Solution> s = Optimize(in, params);
    EXPECT_LT(Clock::now() - start, params.time_budget + kSlack) << seed;
    // Out of time before a first complete plan is the one other proper answer.
    if (!s.ok()) {
      EXPECT_EQ(s.status().code(), StatusCode::kDeadlineExceeded) << s.status().ToString();
      continue;
    }
    EXPECT_TRUE(CheckPlan(in, *s).ok()) << seed;
  }
}

TEST(WorkBudget, MaxCandidatesBoundsTheSearchDeterministically) {
  const Instance in = OnePerBin();
  int reported = 0;
  Params params{.max_candidates = 5, .new_solution = [&](const Solution&) { ++reported; }};
  params.jampack.search_orders = 1'000'000'000;
  const Clock::time_point start = Clock::now();
  Result<Solution> a = Optimize(in, params);
  ASSERT_TRUE(a.ok());
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(30));  // 5 passes, not a billion
  Result<Solution> b = Optimize(in, params);
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(testing_plans::SamePlan(*a, *b));
}

// Plans and every report on the way must not depend on the thread count. Orders where the search
// improves on its first plan many times make a wrong speculation show.
TEST(Threads, GiveTheSamePlanAsOneThreadForAFixedWorkBudget) {
  int searches_that_improved = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Instance in = Random(seed, 150);
    for (Planner planner : {Planner::kJampack, Planner::kAuto}) {
      std::vector<Solution> serial_reports, parallel_reports;
      Params one{.planner = planner,
                 .new_solution = [&](const Solution& s) { serial_reports.push_back(s); }};
      one.jampack.search_orders = 300;
      one.jampack.seed = seed;
      Result<Solution> serial = Optimize(in, one);
      ASSERT_TRUE(serial.ok());
      searches_that_improved += serial_reports.size() > 2;
      for (int threads : {2, 4}) {
        Params many = one;
        many.threads = threads;
        many.new_solution = [&](const Solution& s) { parallel_reports.push_back(s); };
        parallel_reports.clear();
        Result<Solution> parallel = Optimize(in, many);
        ASSERT_TRUE(parallel.ok());
        EXPECT_TRUE(testing_plans::SamePlan(*serial, *parallel))
            << "seed " << seed << ", threads " << threads;
        ASSERT_EQ(serial_reports.size(), parallel_reports.size()) << seed;
        for (std::size_t k = 0; k < serial_reports.size(); ++k) {
          EXPECT_TRUE(testing_plans::SamePlan(serial_reports[k], parallel_reports[k])) << seed;
        }
      }
    }
  }
  EXPECT_GT(searches_that_improved, 0);
}

TEST(NewSolution, ReceivesStrictlyImprovingPlansEndingWithTheResultsBinCount) {
  int cases_with_improvements = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const Instance in = Random(seed, 100);
    std::vector<Solution> seen;
    Params params{.planner = Planner::kAuto,
                  .new_solution = [&](const Solution& s) { seen.push_back(s); }};
    params.jampack.search_orders = 200;
    Result<Solution> result = Optimize(in, params);
    ASSERT_TRUE(result.ok());
    ASSERT_FALSE(seen.empty()) << seed;
    for (std::size_t k = 0; k < seen.size(); ++k) {
      EXPECT_TRUE(CheckPlan(in, seen[k]).ok()) << seed << " report " << k;
      if (k > 0) {
        EXPECT_TRUE(ObjectiveOf(seen[k].bins).BetterThan(ObjectiveOf(seen[k - 1].bins)))
            << seed << " report " << k;
      }
    }
    EXPECT_EQ(seen.back().bins.size(), result->bins.size()) << seed;
    cases_with_improvements += seen.size() > 1;
  }
  EXPECT_GT(cases_with_improvements, 0);  // else the test shows nothing
}

TEST(PlanObjective, FewestBinsThenFullerBinsButTheLast) {
  auto bin_of = [](Length edge) {
    PackedBin b;
    b.placements.push_back({0, 0, {0, 0, 0}, {edge, edge, edge}, 0, 1.0});
    return b;
  };
  const PlanObjective two_full_first = ObjectiveOf({bin_of(4), bin_of(1)});
  const PlanObjective two_full_last = ObjectiveOf({bin_of(1), bin_of(4)});
  const PlanObjective three = ObjectiveOf({bin_of(4), bin_of(4), bin_of(4)});
  EXPECT_TRUE(two_full_first.BetterThan(two_full_last));
  EXPECT_FALSE(two_full_last.BetterThan(two_full_first));
  EXPECT_TRUE(two_full_last.BetterThan(three));
  EXPECT_FALSE(two_full_first.BetterThan(two_full_first));
}

// ---- Stability levels and rules, for every planner (the candidate filter's guarantees) ----

using pallet_orders::MakePalletOrder;
using pallet_orders::PalletSpec;

// Every rule the order asks for, for the stack at every step of each bin's sequence, from the
// plan alone with the load path and equilibrium functions (not the planners' filter).
void ExpectStable(const Instance& in, const Solution& s, const std::string& what) {
  const auto& items = in.items();
  const std::vector<double> masses = StabilityMasses(in);
  const StabilityOptions& o = in.options().stability;
  std::int64_t units = 0;
  for (const Unpacked& u : s.unpacked) units += u.quantity;
  for (const PackedBin& bin : s.bins) {
    units += static_cast<std::int64_t>(bin.placements.size());
    ASSERT_TRUE(IsTopDownBuildable(bin.placements)) << what;
    std::vector<Box> boxes;
    std::vector<double> box_masses;
    std::vector<StackBody> bodies;
    for (std::size_t k = 0; k < bin.placements.size(); ++k) {
      const Placement& p = bin.placements[k];
      ASSERT_EQ(p.sequence, static_cast<int>(k)) << what;
      const ItemType& it = items[p.item];
      const Box box = BoxAt(p.position, p.size);
      for (std::size_t j = 0; j < k; ++j) {
        const ItemType& earlier = items[bin.placements[j].item];
        if (it.pick_class > 0 && earlier.pick_class > 0) {
          EXPECT_LT(earlier.pick_class, it.pick_class + 2) << what << " step " << k;
        }
        if (boxes[j].hi.z == box.lo.z && FootprintOverlap(boxes[j], box) > 0) {
          EXPECT_TRUE(earlier.stackable) << what << " step " << k;
        }
      }
      boxes.push_back(box);
      box_masses.push_back(masses[p.item]);
      bodies.push_back({box, masses[p.item]});
      const std::vector<LoadPathUnit> path = EvaluateLoadPath(boxes, box_masses);
      for (std::size_t j = 0; j <= k; ++j) {
        EXPECT_LE(path[j].load, items[bin.placements[j].item].max_load + 1e-6) << what;
        if (o.level >= StabilityLevel::kCom) {
          EXPECT_GE(path[j].margin, static_cast<double>(o.com_margin) - 1e-6)
              << what << " step " << k << " unit " << j;
        }
      }
      if (o.level == StabilityLevel::kEquilibrium) {
        EquilibriumSettings settings;
        settings.friction = o.friction;
        settings.lateral_g = o.lateral_g;
        settings.walls = in.bin().walls;
        settings.bin = in.bin().size;
        EXPECT_TRUE(StackInEquilibrium(bodies, settings, nullptr)) << what << " step " << k;
      }
    }
    // The reported figures are the final geometry's load path.
    const std::vector<LoadPathUnit> path = EvaluateLoadPath(boxes, box_masses);
    for (std::size_t k = 0; k < path.size(); ++k) {
      EXPECT_NEAR(bin.placements[k].load, path[k].load, 1e-9) << what;
      EXPECT_NEAR(bin.placements[k].com_margin, path[k].margin, 1e-9) << what;
    }
    const auto cog = CentreOfGravity(boxes, box_masses);
    EXPECT_NEAR(bin.cog[2], cog[2], 1e-9) << what;
  }
  EXPECT_EQ(units, in.total_units()) << what;
}

struct LevelCase {
  StabilityLevel level;
  bool rules;
  double lateral_g;
  const char* name;
};

TEST(StabilityLevels, EveryPlannerKeepsEveryRuleAtEveryStep) {
  const LevelCase cases[] = {
      {StabilityLevel::kSupport, true, 0, "support+rules"},
      {StabilityLevel::kCom, false, 0, "com"},
      {StabilityLevel::kCom, true, 0, "com+rules"},
      {StabilityLevel::kEquilibrium, true, 0, "equilibrium+rules"},
      {StabilityLevel::kEquilibrium, false, 0.2, "equilibrium lateral 0.2"},
  };
  int plans = 0;
  for (const LevelCase& c : cases) {
    for (Planner planner : {Planner::kJampack, Planner::kEpFfd, Planner::kAuto}) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const Instance in =
            MakePalletOrder(seed, {.units = 24,
                                   .level = c.level,
                                   .com_margin = c.level > StabilityLevel::kSupport ? 5 : 0,
                                   .lateral_g = c.lateral_g,
                                   .rules = c.rules});
        ASSERT_TRUE(in.strict_stability());
        Params params{.planner = planner, .max_candidates = 30};
        Result<Solution> s = Optimize(in, params);
        ASSERT_TRUE(s.ok()) << s.status().ToString();
        ExpectStable(in, *s,
                     std::string(c.name) + " planner " + std::to_string(static_cast<int>(planner)) +
                         " seed " + std::to_string(seed));
        if (c.level == StabilityLevel::kEquilibrium) EXPECT_GT(s->stability_stats.lp_solves, 0);
        ++plans;
      }
    }
  }
  EXPECT_EQ(plans, 45);
}

// At equilibrium Jampack's search screens orders at com; every plan it offers or returns has
// still been built with the full filter.
TEST(StabilityLevels, JampackSearchOffersOnlyFullyCheckedPlans) {
  int offered = 0, searched_improvements = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Instance in = MakePalletOrder(
        seed, {.units = 40, .level = StabilityLevel::kEquilibrium, .com_margin = 5, .rules = true});
    std::vector<Solution> plans;
    Params params{.max_candidates = 60};
    params.new_solution = [&](const Solution& s) { plans.push_back(s); };
    Result<Solution> s = Optimize(in, params);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    ASSERT_FALSE(plans.empty());
    for (const Solution& p : plans) ExpectStable(in, p, "offered, seed " + std::to_string(seed));
    ExpectStable(in, *s, "result, seed " + std::to_string(seed));
    EXPECT_EQ(plans.back().bins.size(), s->bins.size());
    offered += static_cast<int>(plans.size());
    searched_improvements += static_cast<int>(plans.size()) - 1;
  }
  EXPECT_GT(offered, 4);
  std::printf("offered %d plans, %d from the search\n", offered, searched_improvements);
}

TEST(StabilityLevels, OnlinePlannersFilterToo) {
  const Instance in = MakePalletOrder(
      4, {.units = 30, .level = StabilityLevel::kCom, .com_margin = 5, .rules = true});
  const StabilityContext context(in);
  using Factory = std::unique_ptr<OnlinePlanner> (*)(const StabilityContext&);
  for (Factory make :
       {static_cast<Factory>(&MakeJampackOnline), static_cast<Factory>(&MakeEpFfdOnline)}) {
    std::unique_ptr<OnlinePlanner> planner = make(context);
    std::vector<PackedBin> bins;
    for (int i = 0; i < static_cast<int>(in.items().size()); ++i) {
      const ItemType& item = in.items()[i];
      for (std::int64_t u = 0; u < item.quantity; ++u) {
        std::optional<OnlinePlacement> p = planner->Propose(item, {}, {});
        if (!p) {
          planner->OpenBin();
          bins.emplace_back();
          p = planner->Propose(item, {}, {});
        }
        ASSERT_TRUE(p);
        planner->Commit(item, *p);
        bins[p->bin].placements.push_back(
            {i, u, p->at, p->size, static_cast<int>(bins[p->bin].placements.size()), p->support});
      }
    }
    Solution s;
    s.bins = bins;
    for (PackedBin& b : s.bins) SetLoadPathFigures(in, context.masses(), b);
    ExpectStable(in, s, "online");
    EXPECT_FALSE(planner->Propose(ItemType{.sku = "stranger", .size = {10, 10, 10}}, {}, {}));
  }
}

TEST(StabilityLevels, UnitsThatCannotStandAloneAreUnpackedWithAReason) {
  InstanceBuilder b;
  b.SetBin({{100, 100, 100}});
  b.AddItem({.sku = "stick", .size = {4, 4, 50}, .quantity = 2, .rotation = Rotation::kUpright});
  b.AddItem({.sku = "cube", .size = {20, 20, 20}, .quantity = 2});
  PackingOptions o;
  o.stability = {.level = StabilityLevel::kCom, .com_margin = 5};
  b.SetOptions(o);
  const Instance in = std::move(b).Build().value();
  Result<Solution> s = Optimize(in, {});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->unpacked.size(), 1u);
  EXPECT_EQ(s->unpacked[0].item, 0);
  EXPECT_EQ(s->unpacked[0].quantity, 2);
  EXPECT_NE(s->unpacked[0].reason.find("com_margin"), std::string::npos);
  EXPECT_EQ(s->bins.size(), 1u);

  // A floor with friction 0.5 holds nothing under a lateral 0.6 g.
  InstanceBuilder slide;
  slide.SetBin({{100, 100, 100}});
  slide.AddItem({.sku = "cube", .size = {20, 20, 20}, .quantity = 2, .weight = 3});
  PackingOptions e;
  e.stability = {.level = StabilityLevel::kEquilibrium, .lateral_g = 0.6};
  slide.SetOptions(e);
  Result<Solution> none = Optimize(std::move(slide).Build().value(), {});
  ASSERT_TRUE(none.ok()) << none.status().ToString();
  EXPECT_TRUE(none->bins.empty());
  ASSERT_EQ(none->unpacked.size(), 1u);
  EXPECT_NE(none->unpacked[0].reason.find("equilibrium"), std::string::npos);
}

TEST(StabilityLevels, DefaultPlansGetLoadPathFiguresToo) {
  const Instance in = MakePalletOrder(5, {.units = 40});
  ASSERT_FALSE(in.strict_stability());
  Result<Solution> s = Optimize(in, {});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  const std::vector<double> masses = StabilityMasses(in);
  double on_floor = 0, total = 0;
  for (const PackedBin& bin : s->bins) {
    for (const Placement& p : bin.placements) {
      total += masses[p.item];
      if (p.position.z == 0) on_floor += masses[p.item] + p.load;
    }
    EXPECT_GT(bin.cog[2], 0);
  }
  EXPECT_NEAR(on_floor, total, 1e-6);  // min_support 0.75: nothing floats, the floor takes all
  EXPECT_EQ(s->stability_stats.lp_solves, 0);
}

// A pallet's CoG window: bins are mirrored into it, or cut to the longest fitting prefix of their
// sequence, the rest unpacked with a reason; the checker (own code) agrees either way.
TEST(StabilityLevels, CogWindowMirrorsOrCutsBins) {
  for (StabilityLevel level : {StabilityLevel::kSupport, StabilityLevel::kCom}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const Instance base = MakePalletOrder(seed, {.units = 30, .level = level});
      // A window around the far (+x, +y) quarter: the planners fill from the origin, so only a
      // mirror image or a cut plan can meet it.
      BinType bin = base.bin();
      bin.cog_window = CogWindow{bin.size[0] / 2, bin.size[1] / 2, bin.size[0], bin.size[1], 1.0};
      InstanceBuilder b;
      b.SetBin(bin).SetOptions(base.options());
      for (const ItemType& it : base.items()) b.AddItem(it);
      const Instance in = std::move(b).Build().value();
      Result<Solution> s = Optimize(in, {});
      ASSERT_TRUE(s.ok()) << s.status().ToString();
      const CheckReport report = CheckPlan(in, *s);
      EXPECT_TRUE(report.ok()) << (report.violations.empty() ? "" : report.violations[0]);
      for (const PackedBin& packed : s->bins) {
        EXPECT_GE(packed.cog[0], static_cast<double>(bin.size[0] / 2));
        EXPECT_GE(packed.cog[1], static_cast<double>(bin.size[1] / 2));
      }
      // An unreachable height fraction: every bin is cut to nothing, every unit reported.
      bin.cog_window->max_height_fraction = 0.01;
      InstanceBuilder low;
      low.SetBin(bin).SetOptions(base.options());
      for (const ItemType& it : base.items()) low.AddItem(it);
      const Instance none = std::move(low).Build().value();
      Result<Solution> cut = Optimize(none, {});
      ASSERT_TRUE(cut.ok()) << cut.status().ToString();
      EXPECT_TRUE(cut->bins.empty());
      std::int64_t unpacked = 0;
      for (const Unpacked& u : cut->unpacked) {
        unpacked += u.quantity;
        EXPECT_NE(u.reason.find("cog_window"), std::string::npos) << u.reason;
      }
      EXPECT_EQ(unpacked, none.total_units());
      EXPECT_TRUE(CheckPlan(none, *cut).ok());
    }
  }
}

// Cost and utilization per level (not a test: timings; run with
// --gtest_also_run_disabled_tests --gtest_filter='*StabilityCost*').
TEST(StabilityLevels, DISABLED_StabilityCost) {
  auto run = [](std::int64_t units, StabilityLevel level, double lateral_g, int seeds,
                Planner planner, int search_orders = -1) {
    double seconds = 0, utilization = 0;
    std::int64_t bins = 0, unpacked = 0, lps = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      const Instance in = MakePalletOrder(
          seed, {.units = units, .level = level, .lateral_g = lateral_g, .item_types = 12});
      const std::clock_t t0 = std::clock();  // CPU time: the machine is shared
      Result<Solution> s =
          Optimize(in, {.planner = planner, .jampack = {.search_orders = search_orders}});
      seconds += static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
      EXPECT_TRUE(s.ok());
      bins += static_cast<std::int64_t>(s->bins.size());
      utilization += TotalUtilization(*s, in.bin().size);
      for (const Unpacked& u : s->unpacked) unpacked += u.quantity;
      lps += s->stability_stats.lp_solves;
    }
    std::printf(
        "units %5lld planner %d search %d level %d lateral %.1f: %d orders, mean %.2f ms CPU, bins "
        "%lld, "
        "utilization %.4f, unpacked %lld, LPs %lld\n",
        static_cast<long long>(units), static_cast<int>(planner), search_orders,
        static_cast<int>(level), lateral_g, seeds, 1000 * seconds / seeds,
        static_cast<long long>(bins), utilization / seeds, static_cast<long long>(unpacked),
        static_cast<long long>(lps));
    std::fflush(stdout);
  };
  for (Planner p : {Planner::kJampack, Planner::kEpFfd}) {
    run(1000, StabilityLevel::kSupport, 0, 20, p);
    run(1000, StabilityLevel::kCom, 0, 20, p);
  }
  for (StabilityLevel level :
       {StabilityLevel::kSupport, StabilityLevel::kCom, StabilityLevel::kEquilibrium}) {
    run(200, level, 0, 5, Planner::kJampack);
  }
  // Utilization per level on 100 orders of 50 units (the search at each level).
  for (StabilityLevel level :
       {StabilityLevel::kSupport, StabilityLevel::kCom, StabilityLevel::kEquilibrium}) {
    run(50, level, 0, 100, Planner::kJampack);
  }
  run(50, StabilityLevel::kSupport, 0, 100, Planner::kJampack, 0);
  run(50, StabilityLevel::kEquilibrium, 0.2, 100, Planner::kJampack, 0);
  // lateral_g 0.2: the single pass only (the LPs' cost, four load cases).
  run(200, StabilityLevel::kSupport, 0, 3, Planner::kJampack, 0);
  run(200, StabilityLevel::kEquilibrium, 0, 3, Planner::kJampack, 0);
  run(200, StabilityLevel::kEquilibrium, 0.2, 3, Planner::kJampack, 0);
}

// com's cost on 1000-unit orders (single pass): support and com interleaved per order, five
// rounds, so the shared machine's load changes hit both alike (not a test: timings).
TEST(StabilityLevels, DISABLED_ComCostInterleaved) {
  for (Planner planner : {Planner::kJampack, Planner::kEpFfd}) {
    double seconds[2] = {0, 0};
    for (int round = 0; round < 5; ++round) {
      for (int seed = 1; seed <= 20; ++seed) {
        for (StabilityLevel level : {StabilityLevel::kSupport, StabilityLevel::kCom}) {
          const Instance in =
              MakePalletOrder(seed, {.units = 1000, .level = level, .item_types = 12});
          const std::clock_t t0 = std::clock();
          Result<Solution> s = Optimize(in, {.planner = planner});
          seconds[level == StabilityLevel::kCom] +=
              static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
          ASSERT_TRUE(s.ok());
        }
      }
    }
    std::printf(
        "1000 units, planner %d: support %.3f ms, com %.3f ms CPU per order, com/support %.3f\n",
        static_cast<int>(planner), 1000 * seconds[0] / 100, 1000 * seconds[1] / 100,
        seconds[1] / seconds[0]);
  }
}

// Every planner reserves the buffer: two 10-tick cubes with buffer 0.1 (reservations 11 x 11)
// share a 22 x 11 bin, not a 21 x 11 one, and every plan passes the checker with the buffer.
TEST(OptimizeBuffer, EveryPlannerReservesIt) {
  for (const auto& [width, bins] : {std::pair<Length, std::size_t>{22, 1}, {21, 2}}) {
    InstanceBuilder b;
    b.SetBin({{width, 11, 10}});
    b.AddItem({"a", {10, 10, 10}, 2});
    b.SetOptions({.buffer = 0.1});
    Result<Instance> in = std::move(b).Build();
    ASSERT_TRUE(in.ok());
    for (const PlannerEntry& entry : PlannerRegistry()) {
      Result<Solution> s = Optimize(*in, {.planner = entry.planner});
      ASSERT_TRUE(s.ok()) << entry.name << ": " << s.status().ToString();
      EXPECT_EQ(s->bins.size(), bins) << entry.name << " in a bin " << width << " wide";
      EXPECT_TRUE(s->unpacked.empty()) << entry.name;
      const CheckReport report = CheckPlan(*in, *s);
      EXPECT_TRUE(report.ok()) << entry.name << ": " << report.violations.at(0);
    }
  }
}

// A placement predicate the planner would ignore is refused, never dropped.
TEST(OptimizeBuffer, PlannersThatDoNotConsultThePredicateRefuseIt) {
  InstanceBuilder plain;
  plain.SetBin({{100, 100, 100}});
  plain.AddItem({"a", {10, 10, 10}, 3});
  Result<Instance> unbuffered = std::move(plain).Build();
  ASSERT_TRUE(unbuffered.ok());
  for (Planner p : {Planner::kLayered, Planner::kHeightmap, Planner::kQuasiOnline}) {
    Params params;
    params.planner = p;
    params.accept_placement = [](int, const Box&, std::span<const Box>) { return true; };
    Result<Solution> s = Optimize(*unbuffered, params);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.status().message().find("placement predicate"), std::string::npos);
  }
}

}  // namespace
}  // namespace jp

namespace jp {
namespace {

// allowed_vertical ["x"]: every planner (one orientation enumeration for all) stands the
// 2 x 4 x 8 boxes on their y-z faces only, so every placed height is 2.
TEST(AllowedVertical, EveryPlannerHonoursIt) {
  InstanceBuilder b;
  b.SetBin({{16, 16, 16}});
  ItemType slab{"slab", {2, 4, 8}, 12, 1.0, Rotation::kAny};
  slab.allowed_vertical = 0b001;
  b.AddItem(slab);
  b.SetOptions({.min_support = 0.75});
  const Instance in = std::move(b).Build().value();
  for (const PlannerEntry& entry : PlannerRegistry()) {
    Params p;
    p.planner = entry.planner;
    Result<Solution> s = Optimize(in, p);
    ASSERT_TRUE(s.ok()) << entry.name << ": " << s.status().ToString();
    std::int64_t placed = 0;
    for (const PackedBin& bin : s->bins) {
      for (const Placement& q : bin.placements) {
        EXPECT_EQ(q.size[2], 2) << entry.name;
        ++placed;
      }
    }
    EXPECT_EQ(placed, 12) << entry.name;
    CheckReport report = CheckPlan(in, *s);
    EXPECT_TRUE(report.ok()) << entry.name << ": "
                             << (report.violations.empty() ? "" : report.violations[0]);
  }
}

}  // namespace
}  // namespace jp
