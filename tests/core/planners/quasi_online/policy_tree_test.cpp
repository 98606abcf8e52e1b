// The policy tree (Algorithm 3) on hand-built plans and on a three-item case where the oracle's
// own first placement fails some arrival orders and another placement serves them all.
#include "core/planners/quasi_online/policy_tree.h"

#include <gtest/gtest.h>

#include "core/stability/stability_model.h"

namespace jp {
namespace {

PlannedUnit At(int type, Point lo, Dims d) { return {type, BoxAt(lo, d), 1.0, {}}; }

TEST(PolicyTree, APlanRequiresWhatIsUnderAUnitBeforeIt) {
  // 0 on the floor, 1 on top of 0, 2 beside them: 1 may come only after 0.
  const std::vector<Plan> pool = {PlanOf(
      {At(0, {0, 0, 0}, {2, 2, 1}), At(1, {0, 0, 1}, {2, 2, 1}), At(2, {2, 0, 0}, {2, 2, 2})})};
  EXPECT_TRUE(pool[0].units[0].below.empty());
  EXPECT_EQ(pool[0].units[1].below, std::vector<int>{0});
  EXPECT_TRUE(pool[0].units[2].below.empty());
  PlanView view = FreshView(pool, 0);
  EXPECT_TRUE(NextLocations(pool[0], view, 1).empty());  // not compatible with 1 first
  EXPECT_FALSE(Advance(pool[0], view, 1, pool[0].units[1].box));
  EXPECT_FALSE(Unconstrained(pool[0], view, std::vector<int>{0, 1, 2}));  // line 3: an edge
  ASSERT_TRUE(Advance(pool[0], view, 0, pool[0].units[0].box));
  EXPECT_EQ(NextLocations(pool[0], view, 1), std::vector<Box>{pool[0].units[1].box});
  // With 0 packed the rest has no edges: every order of {1, 2} is compatible.
  EXPECT_TRUE(Unconstrained(pool[0], view, std::vector<int>{2, 1}));
  EXPECT_FALSE(Unconstrained(pool[0], view, std::vector<int>{2, 2}));  // not the plan's units
}

TEST(PolicyTree, TheLocationCompatibleWithTheMostPlansComesFirst) {
  const Dims d{1, 1, 1};
  const std::vector<Plan> pool = {PlanOf({At(0, {1, 0, 0}, d)}), PlanOf({At(0, {0, 0, 0}, d)}),
                                  PlanOf({At(0, {0, 0, 0}, d)})};
  std::vector<PlanView> views;
  for (int p = 0; p < 3; ++p) views.push_back(FreshView(pool, p));
  const auto locations = LocationsByPlans(pool, views, 0);
  ASSERT_EQ(locations.size(), 2u);
  EXPECT_EQ(locations[0].first, BoxAt({0, 0, 0}, d));
  EXPECT_EQ(locations[0].second, 2);
  EXPECT_EQ(locations[1].second, 1);
}

// A 2 x 1 x 3 bin; A is 1 x 1 x 2 as given (standing) and may be laid down; B and C are
// 2 x 1 x 1, fixed. The oracle stands A in the corner (Algorithm 6 keeps the given vertical
// extent first); then neither B nor C finds a place (on A alone half the base is supported,
// under min_support 0.75). Laid down, A carries B and C in either order.
struct ThreeItems {
  Instance instance;
  static ThreeItems Make() {
    InstanceBuilder b;
    b.SetBin(BinType{{2, 1, 3}});
    b.AddItem({"A", {1, 1, 2}, 1, 0, Rotation::kAny});
    b.AddItem({"B", {2, 1, 1}, 1, 0, Rotation::kNone});
    b.AddItem({"C", {2, 1, 1}, 1, 0, Rotation::kNone});
    Result<Instance> in = std::move(b).Build();
    EXPECT_TRUE(in.ok());
    return {std::move(in).value()};
  }
};

TEST(PolicyTree, OneArrivalOrderForcesADifferentFirstPlacement) {
  const ThreeItems case_ = ThreeItems::Make();
  const Instance& in = case_.instance;
  const StabilityContext stability(in);
  const QuasiOnlineOracle oracle(in.items(), {{1, 10}, 100, in.options().min_support, 1e9},
                                 stability.strict());
  const HeightmapBin empty = NewHeightmapBin(in.bin(), 1, &stability);
  const std::optional<PlacementCandidate> standing = oracle.Place(empty, 0);
  ASSERT_TRUE(standing);
  EXPECT_EQ(standing->size, (Dims{1, 1, 2}));
  // The oracle alone, A first: neither B nor C fits after it, in either order.
  const std::vector<PlannedUnit> a_standing = {{0, BoxAt(standing->at, standing->size), 1, {}}};
  HeightmapBin after_a = empty;
  PlaceInHeightmapBin(after_a, a_standing[0].box, 0, 0);
  for (const ArrivalOrder& rest : {ArrivalOrder{1, 2}, ArrivalOrder{2, 1}}) {
    EXPECT_FALSE(OfflinePack(oracle, after_a, a_standing, rest).has_value());
  }
  const std::vector<ArrivalOrder> orders = {{0, 1, 2}, {0, 2, 1}};
  {
    PolicyTree tree(oracle, {}, {});
    EXPECT_EQ(tree.Search(empty, 0, *standing, orders), TreeOutcome::kFailure);
  }
  const PlacementCandidate lying{{0, 0, 0}, {2, 1, 1}, 1.0};
  PolicyTree tree(oracle, {}, {});
  EXPECT_EQ(tree.Search(empty, 0, lying, orders), TreeOutcome::kSuccess);
  EXPECT_GE(tree.planner_calls(), 1);
  // Each plan the tree built keeps A laid down and packs B and C.
  ASSERT_FALSE(tree.pool().empty());
  for (const Plan& plan : tree.pool()) {
    ASSERT_EQ(plan.units.size(), 3u);
    EXPECT_EQ(plan.units[0].box, BoxAt(lying.at, lying.size));
  }
}

TEST(PolicyTree, ASiblingsPlanRescuesAChildWhoseReplanningFails) {
  // A 4 x 2 floor, everything one high and fixed: B (2 x 1) goes first in the corner. If A
  // (1 x 2) comes next the oracle puts it at x = 2 and C (3 x 1) no longer fits; the plan made
  // for "C then A" puts A at x = 3, which serves "A then C" too.
  InstanceBuilder b;
  b.SetBin(BinType{{4, 2, 1}});
  b.AddItem({"A", {1, 2, 1}, 1, 0, Rotation::kNone});
  b.AddItem({"B", {2, 1, 1}, 1, 0, Rotation::kNone});
  b.AddItem({"C", {3, 1, 1}, 1, 0, Rotation::kNone});
  Result<Instance> in = std::move(b).Build();
  ASSERT_TRUE(in.ok());
  const StabilityContext stability(*in);
  const QuasiOnlineOracle oracle(in->items(), {{1, 10}, 100, 0.75, 1e9}, false);
  const HeightmapBin empty = NewHeightmapBin(in->bin(), 1, &stability);
  const PlacementCandidate corner{{0, 0, 0}, {2, 1, 1}, 1.0};
  EXPECT_FALSE(OfflinePack(oracle, empty, {}, ArrivalOrder{1, 0, 2}).has_value());
  PolicyTree tree(oracle, {}, {});
  EXPECT_EQ(tree.Search(empty, 1, corner, {{1, 0, 2}, {1, 2, 0}}), TreeOutcome::kSuccess);
}

TEST(PolicyTree, AnExhaustedBudgetSaysSo) {
  const ThreeItems case_ = ThreeItems::Make();
  const Instance& in = case_.instance;
  const StabilityContext stability(in);
  const QuasiOnlineOracle oracle(in.items(), {{1, 10}, 100, 0.75, 1e9}, false);
  const HeightmapBin empty = NewHeightmapBin(in.bin(), 1, &stability);
  const PlacementCandidate lying{{0, 0, 0}, {2, 1, 1}, 1.0};
  PolicyTree no_calls(oracle, {}, {.max_planner_calls = 0});
  EXPECT_EQ(no_calls.Search(empty, 0, lying, {{0, 1, 2}}), TreeOutcome::kOutOfBudget);
  PolicyTree past_deadline(oracle, {}, {.deadline = std::chrono::steady_clock::time_point::min()});
  EXPECT_EQ(past_deadline.Search(empty, 0, lying, {{0, 1, 2}}), TreeOutcome::kOutOfBudget);
}

// A 2 x 1 x 3 bin, min_support 0.75: A (1 x 1 x 2, may be laid down) first, then S (1 x 1 x 1)
// and W (2 x 1 x 1), fixed, in either order. Standing, A leaves W nowhere (half supported on
// A, or too high on S): no order packs. Laid down, A carries W then S, but not S then W (S on
// A leaves W half supported): one order of the two. No first placement packs both.
struct PartlyCovered {
  Instance instance;
  static PartlyCovered Make() {
    InstanceBuilder b;
    b.SetBin(BinType{{2, 1, 3}});
    b.AddItem({"A", {1, 1, 2}, 1, 0, Rotation::kAny});
    b.AddItem({"S", {1, 1, 1}, 1, 0, Rotation::kNone});
    b.AddItem({"W", {2, 1, 1}, 1, 0, Rotation::kNone});
    Result<Instance> in = std::move(b).Build();
    EXPECT_TRUE(in.ok());
    return {std::move(in).value()};
  }
};

TEST(PolicyTree, AFailingTreeCountsTheOrdersItPacks) {
  const PartlyCovered case_ = PartlyCovered::Make();
  const Instance& in = case_.instance;
  const StabilityContext stability(in);
  const QuasiOnlineOracle oracle(in.items(), {{1, 10}, 100, 0.75, 1e9}, stability.strict());
  const HeightmapBin empty = NewHeightmapBin(in.bin(), 1, &stability);
  const std::vector<ArrivalOrder> orders = {{0, 1, 2}, {0, 2, 1}};
  const PlacementCandidate standing{{0, 0, 0}, {1, 1, 2}, 1.0};
  const PlacementCandidate lying{{0, 0, 0}, {2, 1, 1}, 1.0};
  PolicyTree stand(oracle, {}, {});
  EXPECT_EQ(stand.Search(empty, 0, standing, orders), TreeOutcome::kFailure);
  EXPECT_EQ(stand.covered(), 0u);
  PolicyTree lie(oracle, {}, {});
  EXPECT_EQ(lie.Search(empty, 0, lying, orders), TreeOutcome::kFailure);
  EXPECT_EQ(lie.covered(), 1u);  // W then S
  PolicyTree one(oracle, {}, {});
  EXPECT_EQ(one.Search(empty, 0, lying, {{0, 2, 1}}), TreeOutcome::kSuccess);
  EXPECT_EQ(one.covered(), 1u);
  // The ThreeItems case: success covers every order.
  const ThreeItems three = ThreeItems::Make();
  const StabilityContext three_stability(three.instance);
  const QuasiOnlineOracle three_oracle(three.instance.items(), {{1, 10}, 100, 0.75, 1e9}, false);
  PolicyTree all(three_oracle, {}, {});
  EXPECT_EQ(all.Search(NewHeightmapBin(three.instance.bin(), 1, &three_stability), 0, lying,
                       {{0, 1, 2}, {0, 2, 1}}),
            TreeOutcome::kSuccess);
  EXPECT_EQ(all.covered(), 2u);
}

TEST(PolicyTree, OfflinePackPastItsDeadlineIsOutOfTimeNotAFailure) {
  const ThreeItems case_ = ThreeItems::Make();
  const Instance& in = case_.instance;
  const StabilityContext stability(in);
  const QuasiOnlineOracle oracle(in.items(), {{1, 10}, 100, 0.75, 1e9}, false);
  const HeightmapBin empty = NewHeightmapBin(in.bin(), 1, &stability);
  const ArrivalOrder packs = {1, 2, 0};  // B, C stacked, A laid on top
  ASSERT_TRUE(OfflinePack(oracle, empty, {}, packs).has_value());
  bool out_of_time = true;
  EXPECT_TRUE(OfflinePack(oracle, empty, {}, packs,
                          std::chrono::steady_clock::now() + std::chrono::hours(24), out_of_time)
                  .has_value());
  EXPECT_FALSE(out_of_time);
  EXPECT_FALSE(OfflinePack(oracle, empty, {}, packs, std::chrono::steady_clock::time_point::min(),
                           out_of_time)
                   .has_value());
  EXPECT_TRUE(out_of_time);
  // Inside the tree, a replanning past the deadline makes the search out of budget.
  PolicyTree tree(oracle, {}, {.deadline = std::chrono::steady_clock::time_point::min()});
  EXPECT_EQ(tree.Search(empty, 0, {{0, 0, 0}, {2, 1, 1}, 1.0}, {{0, 1, 2}}),
            TreeOutcome::kOutOfBudget);
}

}  // namespace
}  // namespace jp
