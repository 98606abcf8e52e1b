// Property test: random orders through both planners, every plan must pass the independent
// checker. Deterministic; a failure names its seed. Reproduce one with
//   JP_PROPERTY_SEED=<seed> core_tests --gtest_filter='PlanProperty.*'
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <map>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "core/check/checker.h"
#include "core/optimize.h"
#include "core/planners/registry.h"
#include "tests/core/random_orders.h"

namespace jp {
namespace {

using random_orders::MakeRandomOrder;
using random_orders::RandomOrder;
using random_orders::RandomOrderSpec;

constexpr std::uint64_t kFirstSeed = 1000;
constexpr int kOrders = 10000;

std::string Name(Planner p) { return std::string(EntryOf(p).name); }  // the registry's name

// Own fit test (not Optimize's): may the item go into an empty bin at all?
bool FitsEmptyBin(const ItemType& it, const BinType& bin) {
  if (it.weight > bin.max_weight) return false;
  const Dims& s = it.size;
  const Dims& b = bin.size;
  if (it.rotation == Rotation::kNone) return s[0] <= b[0] && s[1] <= b[1] && s[2] <= b[2];
  if (it.rotation == Rotation::kUpright) {
    return s[2] <= b[2] && ((s[0] <= b[0] && s[1] <= b[1]) || (s[1] <= b[0] && s[0] <= b[1]));
  }
  Dims ss = s, bb = b;
  std::sort(ss.begin(), ss.end());
  std::sort(bb.begin(), bb.end());
  return ss[0] <= bb[0] && ss[1] <= bb[1] && ss[2] <= bb[2];
}

// Empty if the plan is valid and complete; otherwise what is wrong.
std::string Problems(const Instance& in, Planner planner, int search_orders, std::size_t* bins_used,
                     std::chrono::milliseconds budget = {}) {
  Params params;
  params.planner = planner;
  params.jampack.search_orders = search_orders;
  params.time_budget = budget;
  Result<Solution> plan = Optimize(in, params);
  // With a budget, running out of time before any complete plan is a proper answer.
  if (!plan.ok() && budget.count() > 0 && plan.status().code() == StatusCode::kDeadlineExceeded) {
    return "";
  }
  if (!plan.ok()) return "Optimize failed: " + plan.status().ToString();
  *bins_used = plan->bins.size();
  std::string out;
  for (const std::string& v : CheckPlan(in, *plan).violations) out += "  " + v + "\n";
  // Planners must place every unit that fits an empty bin; the checker only checks accounting.
  for (const Unpacked& u : plan->unpacked) {
    if (u.item >= 0 && u.item < static_cast<int>(in.items().size()) &&
        FitsEmptyBin(in.items()[u.item], in.bin())) {
      out += "  sku " + in.items()[u.item].sku + " fits an empty bin but " +
             std::to_string(u.quantity) + " units are unpacked (" + u.reason + ")\n";
    }
  }
  if (static_cast<std::int64_t>(plan->bins.size()) < plan->volume_lower_bound) {
    out += "  fewer bins than the volume lower bound\n";
  }
  return out;
}

// Runs one order through both planners (Jampack with `search_orders` further unit orders after
// the paper's pass); false after a failure was reported.
bool CheckOrder(const RandomOrder& order, int search_orders,
                std::map<std::string, std::size_t>* bins_by_planner,
                std::chrono::milliseconds budget = {}) {
  if (!order.valid) {
    ADD_FAILURE() << "generator made an invalid order: " << order.description;
    return false;
  }
  bool ok = true;
  for (Planner planner : {Planner::kJampack, Planner::kEpFfd}) {
    std::size_t bins = 0;
    const std::string problems = Problems(order.instance, planner, search_orders, &bins, budget);
    (*bins_by_planner)[Name(planner)] += bins;
    if (!problems.empty()) {
      ADD_FAILURE() << Name(planner) << " on " << order.description << "\n" << problems;
      ok = false;
    }
  }
  return ok;
}

// The paper's single pass for most orders (fast); every 40th also runs a short order search and
// every 500th the automatic (production) search.
int SearchOrdersFor(std::uint64_t k) { return k % 500 == 0 ? -1 : k % 40 == 0 ? 30 : 0; }

std::uint64_t SeedFromEnvironment() {
  const char* s = std::getenv("JP_PROPERTY_SEED");
  return s == nullptr ? 0 : std::strtoull(s, nullptr, 10);
}

TEST(PlanProperty, RandomOrdersPassTheCheckerWithBothPlanners) {
  std::map<std::string, std::size_t> bins;
  if (std::uint64_t only = SeedFromEnvironment(); only != 0) {
    CheckOrder(MakeRandomOrder(only), SearchOrdersFor(only - kFirstSeed), &bins);
    return;
  }
  int failures = 0;
  for (int k = 0; k < kOrders && failures < 5; ++k) {
    if (!CheckOrder(MakeRandomOrder(kFirstSeed + k), SearchOrdersFor(k), &bins)) ++failures;
  }
  // Both planners must have had real work to do.
  EXPECT_GT(bins["jampack"], static_cast<std::size_t>(kOrders));
  EXPECT_GT(bins["ep-ffd"], static_cast<std::size_t>(kOrders));
}

// A handful of orders of 1000-3000 units, for bins holding hundreds of items.
TEST(PlanProperty, LargeOrdersPassTheChecker) {
  std::map<std::string, std::size_t> bins;
  RandomOrderSpec spec;
  spec.max_units = 3000;
  spec.min_item_types = 100;
  spec.max_item_types = 200;
  for (std::uint64_t seed : {7u, 11u, 23u, 42u, 99u, 123u}) {
    if (!CheckOrder(MakeRandomOrder(seed, spec), 0, &bins)) break;
  }
}

TEST(PlanProperty, BudgetedSearchReturnsValidPlans) {
  // The order search stops at the budget and returns the best plan so far.
  std::map<std::string, std::size_t> bins;
  RandomOrderSpec spec;
  spec.max_units = 300;
  spec.max_item_types = 30;
  for (std::uint64_t seed : {5u, 17u, 31u, 64u}) {
    if (!CheckOrder(MakeRandomOrder(seed, spec), -1, &bins, std::chrono::milliseconds(50))) break;
  }
}

// All-pairs references for the checker's sweeps.
bool BruteForceOverlapOrOutside(const Dims& bin_size, const PackedBin& bin) {
  const Box bin_box{{0, 0, 0}, {bin_size[0], bin_size[1], bin_size[2]}};
  for (const Placement& a : bin.placements) {
    const Box ba = BoxAt(a.position, a.size);
    if (!Contains(bin_box, ba)) return true;
    for (const Placement& b : bin.placements) {
      if (&a != &b && Overlaps(ba, BoxAt(b.position, b.size))) return true;
    }
  }
  return false;
}

bool BruteForceOutOfOrder(const PackedBin& bin) {
  for (const Placement& a : bin.placements) {
    for (const Placement& b : bin.placements) {
      const Box ba = BoxAt(a.position, a.size), bb = BoxAt(b.position, b.size);
      if (FootprintOverlap(ba, bb) > 0 && ba.hi.z <= bb.lo.z && a.sequence > b.sequence)
        return true;
    }
  }
  return false;
}

bool Mentions(const CheckReport& r, const std::string& needle) {
  return std::any_of(r.violations.begin(), r.violations.end(),
                     [&](const std::string& v) { return v.find(needle) != std::string::npos; });
}

// Valid plans with one placement shifted by a tick, or two sequence numbers swapped: the checker
// must flag exactly the ones the all-pairs reference finds broken.
TEST(CheckerProperty, AgreesWithBruteForceOnMutatedPlans) {
  std::mt19937_64 rng(5);
  int broken_geometry = 0, broken_order = 0;
  for (int k = 0; k < 400; ++k) {
    const std::uint64_t seed = 50000 + k;
    RandomOrder order = MakeRandomOrder(seed);
    Params params;
    params.planner = k % 2 == 0 ? Planner::kEpFfd : Planner::kJampack;
    params.jampack.search_orders = 0;
    Result<Solution> plan = Optimize(order.instance, params);
    ASSERT_TRUE(plan.ok()) << order.description;
    if (plan->bins.empty()) continue;
    Solution s = *plan;
    PackedBin& bin = s.bins[rng() % s.bins.size()];
    const std::size_t n = bin.placements.size();
    if (k % 4 < 2) {
      Placement& p = bin.placements[rng() % n];
      const Length delta = rng() % 2 == 0 ? 1 : -1;
      const int axis = static_cast<int>(rng() % 3);
      (axis == 0 ? p.position.x : axis == 1 ? p.position.y : p.position.z) += delta;
      const bool broken = BruteForceOverlapOrOutside(order.instance.bin().size, bin);
      broken_geometry += broken ? 1 : 0;
      const CheckReport r = CheckPlan(order.instance, s);
      EXPECT_EQ(Mentions(r, " overlap") || Mentions(r, "not inside the bin"), broken)
          << order.description;
    } else {
      std::swap(bin.placements[rng() % n].sequence, bin.placements[rng() % n].sequence);
      const bool broken = BruteForceOutOfOrder(bin);
      broken_order += broken ? 1 : 0;
      EXPECT_EQ(Mentions(CheckPlan(order.instance, s), "not buildable from above"), broken)
          << order.description;
    }
  }
  // The mutations must actually break plans often enough to mean something.
  EXPECT_GT(broken_geometry, 40);
  EXPECT_GT(broken_order, 20);
}

// Regression (found by seeds 1028 and 1032): a unit placed later under an overhang raised the
// overhanging unit's support, but the plan kept the value known when it was placed.
TEST(PlanProperty, SupportCountsUnitsFilledInUnderAnOverhang) {
  InstanceBuilder builder;
  builder.SetBin({{10, 10, 10}})
      .AddItem({"A", {5, 10, 5}, 1, 0, Rotation::kNone})
      .AddItem({"B", {10, 10, 2}, 1, 0, Rotation::kNone})
      .AddItem({"C", {5, 10, 5}, 1, 0, Rotation::kNone})
      .SetOptions({0.0, false});  // keep the given order: B comes before C
  Result<Instance> in = std::move(builder).Build();
  ASSERT_TRUE(in.ok());
  for (Planner planner : {Planner::kJampack, Planner::kEpFfd}) {
    Params params;
    params.planner = planner;
    params.jampack.search_orders = 0;
    Result<Solution> plan = Optimize(*in, params);
    ASSERT_TRUE(plan.ok()) << Name(planner);
    CheckReport r = CheckPlan(*in, *plan);
    EXPECT_TRUE(r.ok()) << Name(planner) << ": " << (r.ok() ? "" : r.violations[0]);
    for (const Placement& p : plan->bins.at(0).placements) {
      if (p.item == 1) {
        EXPECT_EQ(p.position.z, 5) << Name(planner);  // on A, overhanging where C goes
        EXPECT_DOUBLE_EQ(p.support, 1.0) << Name(planner);
      }
    }
  }
}

// Planning buffer 0.1 on random orders (without a cog_window, which the buffer does not offer
// yet): every plan passes the checker (reservations apart, support on real boxes), every
// reservation lies inside the bin (or its overhang), and only units whose reservation fits no
// empty bin are unpacked.
constexpr double kBuffer = 0.1;

Instance Buffered(const RandomOrder& order) {
  BinType bin = order.instance.bin();
  bin.cog_window.reset();
  PackingOptions options = order.instance.options();
  options.buffer = kBuffer;
  InstanceBuilder builder;
  builder.SetBin(bin).SetOptions(options);
  for (const ItemType& item : order.instance.items()) builder.AddItem(item);
  Result<Instance> in = std::move(builder).Build();
  EXPECT_TRUE(in.ok()) << in.status().ToString();
  return std::move(in).value();
}

// The number of units placed; failures are reported.
std::size_t ExpectBufferedPlanValid(const Instance& in, const Params& params,
                                    const std::string& description) {
  const std::string what = Name(params.planner) + " on " + description;
  Result<Solution> plan = Optimize(in, params);
  EXPECT_TRUE(plan.ok()) << what << ": " << plan.status().ToString();
  if (!plan.ok()) return 0;
  const CheckReport report = CheckPlan(in, *plan);
  EXPECT_TRUE(report.ok()) << what << ": " << report.violations.at(0);
  const BinType& bin = in.bin();
  const Length ox = bin.is_pallet() ? bin.overhang[0] : 0;
  const Length oy = bin.is_pallet() ? bin.overhang[1] : 0;
  std::size_t placed = 0;
  for (const PackedBin& b : plan->bins) {
    for (const Placement& p : b.placements) {
      const Box r = ReservationOf(BoxAt(p.position, p.size), kBuffer);
      EXPECT_TRUE(r.lo.x >= -ox && r.lo.y >= -oy && r.hi.x <= bin.size[0] + ox &&
                  r.hi.y <= bin.size[1] + oy)
          << what;
      ++placed;
    }
  }
  for (const Unpacked& u : plan->unpacked) {
    const ItemType& item = in.items()[u.item];
    bool fits = false;
    for (const Dims& d : AllowedOrientations(item)) {
      const Dims r = ReservedSize(d, kBuffer);
      fits = fits || (r[0] <= bin.size[0] && r[1] <= bin.size[1] && r[2] <= bin.size[2]);
    }
    EXPECT_FALSE(fits && item.weight <= bin.max_weight &&
                 u.reason.find("rotation") != std::string::npos)
        << what << ": " << u.reason;
  }
  return placed;
}

TEST(PlanProperty, BufferedOrdersPassTheChecker) {
  constexpr int kBufferOrders = 300;
  std::size_t placed = 0;
  for (int k = 0; k < kBufferOrders; ++k) {
    const RandomOrder order = MakeRandomOrder(kFirstSeed + k);
    ASSERT_TRUE(order.valid) << order.description;
    const Instance in = Buffered(order);
    for (Planner planner : {Planner::kJampack, Planner::kEpFfd, Planner::kAuto}) {
      Params params;
      params.planner = planner;
      params.jampack.search_orders = k % 20 == 0 ? 10 : 0;
      params.max_candidates = 12;
      placed += ExpectBufferedPlanValid(in, params, order.description);
      if (testing::Test::HasFailure()) return;
    }
  }
  EXPECT_GT(placed, static_cast<std::size_t>(kBufferOrders));
}

// The same for the planners outside the first-fit family: layered (a work budget of 12
// variants), heightmap, and quasi-online (on small orders: its tree search is costly).
TEST(PlanProperty, BufferedOrdersPassTheCheckerLayeredHeightmapQuasiOnline) {
  constexpr int kBufferOrders = 100;
  std::map<std::string, std::size_t> placed;
  for (int k = 0; k < kBufferOrders; ++k) {
    const RandomOrder order = MakeRandomOrder(kFirstSeed + k);
    ASSERT_TRUE(order.valid) << order.description;
    const Instance in = Buffered(order);
    for (Planner planner : {Planner::kLayered, Planner::kHeightmap}) {
      Params params;
      params.planner = planner;
      params.max_candidates = 12;
      placed[Name(planner)] += ExpectBufferedPlanValid(in, params, order.description);
      if (testing::Test::HasFailure()) return;
    }
    const RandomOrder small =
        MakeRandomOrder(kFirstSeed + k, {.max_units = 8, .max_item_types = 5});
    ASSERT_TRUE(small.valid) << small.description;
    Params params;
    params.planner = Planner::kQuasiOnline;
    placed[Name(params.planner)] +=
        ExpectBufferedPlanValid(Buffered(small), params, small.description);
    if (testing::Test::HasFailure()) return;
  }
  for (Planner planner : {Planner::kLayered, Planner::kHeightmap, Planner::kQuasiOnline}) {
    EXPECT_GT(placed[Name(planner)], static_cast<std::size_t>(kBufferOrders)) << Name(planner);
  }
}

}  // namespace
}  // namespace jp
