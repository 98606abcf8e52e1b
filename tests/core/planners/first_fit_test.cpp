// The first-fit skeleton's shortcuts (core/planners/first_fit.h: a bin that refused an item is
// not asked again for its next unit until it changes) and Jampack's rejections before the exact
// support test (jampack_policy.h: each free box's sorted extents, carried area and carried
// bounds) must not change a plan. The oracle is the pass as it was before them: the policy's
// FirstFit as the plain loop over ICPs and orientations with the exact support query, in a
// skeleton that asks every open bin for every unit.
#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/planners/ep_ffd/ep_ffd_policy.h"
#include "core/planners/first_fit.h"
#include "core/planners/jampack/jampack_policy.h"
#include "core/stability/stability_model.h"
#include "tests/core/random_orders.h"

namespace jp {
namespace {

// `Inner` in a skeleton that remembers no refusals (Filters() true switches the memo off; the
// units given fit an empty bin, so Filters()'s other effect never shows).
template <class Inner>
struct AskingEveryBin {
  using Bin = typename Inner::Bin;
  const Inner& inner;
  Bin NewBin() const { return inner.NewBin(); }
  bool MayFit(const Bin& b, Volume v, const Dims& s) const { return inner.MayFit(b, v, s); }
  std::optional<PlacementCandidate> FirstFit(const Bin& b, const std::vector<Dims>& o, int item,
                                             double weight, int bin_index) const {
    return inner.FirstFit(b, o, item, weight, bin_index);
  }
  bool Filters() const { return true; }
  void Place(Bin& b, const Box& placed, int item, double weight) const {
    inner.Place(b, placed, item, weight);
  }
  void Prune(Bin& b, Length e, Volume v) const { inner.Prune(b, e, v); }
  bool Spent(const Bin& b, Volume v) const { return inner.Spent(b, v); }
};

// Jampack's FirstFit before the rejections (no stability filter, no placement predicate: the
// orders here are not strict).
struct PlainJampack : AskingEveryBin<JampackPolicy> {
  BinType bin_type;
  double min_support;
  double buffer;
  std::optional<PlacementCandidate> FirstFit(const Bin& bin, const std::vector<Dims>& orientations,
                                             int, double weight, int) const {
    if (bin.contents.weight() + weight > bin_type.max_weight) return std::nullopt;
    for (const Box& c : bin.space.boxes()) {
      for (const Dims& d : orientations) {
        const Dims r = buffer > 0 ? ReservedSize(d, buffer) : d;
        if (c.hi.x - c.lo.x < r[0] || c.hi.y - c.lo.y < r[1] || c.hi.z - c.lo.z < r[2]) continue;
        const Point off = buffer > 0 ? ReservationOffset(d, buffer) : Point{0, 0, 0};
        const Point at{c.lo.x + off.x, c.lo.y + off.y, c.lo.z + off.z};
        const double support = bin.contents.SupportFraction(BoxAt(at, d));
        if (support < min_support) continue;
        return PlacementCandidate{at, d, support};
      }
    }
    return std::nullopt;
  }
};

// The order's units in the planner's order, less those no empty bin takes (Optimize moves them
// to unpacked before any pass).
template <class Policy>
std::vector<Unit> UnitsThatFit(const Instance& instance, const Policy& policy) {
  std::vector<Unit> units;
  for (int i = 0; i < static_cast<int>(instance.items().size()); ++i) {
    const ItemType& item = instance.items()[i];
    const bool fits =
        policy.FirstFit(policy.NewBin(), AllowedOrientations(item), i, item.weight, 0).has_value();
    for (std::int64_t u = 0; fits && u < item.quantity; ++u) units.push_back({i, u});
  }
  if (instance.options().sort_items) SortByBaseAreaThenHeight(instance, units);
  return units;
}

// Same placements, in the same order, with the same support, bin by bin.
void ExpectSamePass(const Result<std::vector<PackedBin>>& got,
                    const Result<std::vector<PackedBin>>& want, const std::string& what) {
  ASSERT_TRUE(got.ok()) << what << ": " << got.status().ToString();
  ASSERT_TRUE(want.ok()) << what << ": " << want.status().ToString();
  ASSERT_EQ(got->size(), want->size()) << what;
  for (std::size_t b = 0; b < got->size(); ++b) {
    const std::vector<Placement>& g = (*got)[b].placements;
    const std::vector<Placement>& w = (*want)[b].placements;
    ASSERT_EQ(g.size(), w.size()) << what << ", bin " << b;
    for (std::size_t k = 0; k < g.size(); ++k) {
      EXPECT_EQ(g[k].item, w[k].item) << what << ", bin " << b << ", placement " << k;
      EXPECT_EQ(g[k].unit, w[k].unit) << what << ", bin " << b << ", placement " << k;
      EXPECT_EQ(g[k].position, w[k].position) << what << ", bin " << b << ", placement " << k;
      EXPECT_EQ(g[k].size, w[k].size) << what << ", bin " << b << ", placement " << k;
      EXPECT_EQ(g[k].support, w[k].support) << what << ", bin " << b << ", placement " << k;
    }
  }
}

void ExpectJampackUnchanged(const Instance& instance, double buffer, const std::string& what) {
  const StabilityContext stability(instance);
  const double min_support = instance.options().min_support;
  const JampackPolicy policy(instance.bin(), min_support, &stability, buffer);
  const PlainJampack plain{{policy}, instance.bin(), min_support, buffer};
  const std::vector<Unit> units = UnitsThatFit(instance, policy);
  ExpectSamePass(FirstFitPass(instance, units, policy, nullptr),
                 FirstFitPass(instance, units, plain, nullptr), what);
}

void ExpectEpFfdUnchanged(const Instance& instance, const std::string& what) {
  const StabilityContext stability(instance);
  const EpFfdPolicy policy(instance.bin(), instance.options().min_support, &stability);
  const AskingEveryBin<EpFfdPolicy> asking{policy};
  const std::vector<Unit> units = UnitsThatFit(instance, policy);
  ExpectSamePass(FirstFitPass(instance, units, policy, nullptr),
                 FirstFitPass(instance, units, asking, nullptr), what);
}

TEST(FirstFitShortcuts, JampackPassIsUnchangedOnRandomOrders) {
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    random_orders::RandomOrderSpec spec;
    if (seed > 300) spec = {.max_units = 400, .min_item_types = 10, .max_item_types = 60};
    const random_orders::RandomOrder order = random_orders::MakeRandomOrder(seed, spec);
    ASSERT_TRUE(order.valid) << order.description;
    const double buffer = seed % 3 == 0 ? 0.1 : 0;
    ExpectJampackUnchanged(order.instance, buffer,
                           order.description + " buffer " + std::to_string(buffer));
    if (HasFatalFailure()) return;
  }
}

TEST(FirstFitShortcuts, EpFfdPassIsUnchangedOnRandomOrders) {
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const random_orders::RandomOrder order = random_orders::MakeRandomOrder(seed);
    ASSERT_TRUE(order.valid) << order.description;
    ExpectEpFfdUnchanged(order.instance, order.description);
    if (HasFatalFailure()) return;
  }
}

// The scaling benchmark's kind of order (docs/benchmarks.md, "Scaling"), where hundreds of bins
// stay open: lines of 10 units, edges 10..50 in a 100^3 bin, at each support level.
TEST(FirstFitShortcuts, JampackPassIsUnchangedOnManyOpenBins) {
  for (double min_support : {0.0, 0.5, 0.75, 1.0}) {
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<Length> edge(10, 50);
    InstanceBuilder b;
    b.SetBin({{100, 100, 100}});
    for (int i = 0; i < 300; ++i)
      b.AddItem({"u" + std::to_string(i), {edge(rng), edge(rng), edge(rng)}, 10});
    b.SetOptions({.min_support = min_support});
    Result<Instance> instance = std::move(b).Build();
    ASSERT_TRUE(instance.ok()) << instance.status().ToString();
    const std::string what = "min_support " + std::to_string(min_support);
    ExpectJampackUnchanged(*instance, 0, what);
    ExpectJampackUnchanged(*instance, 0.1, what + " buffer 0.1");
  }
}

}  // namespace
}  // namespace jp
