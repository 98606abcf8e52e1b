// The orders the policy tree branches over: lookahead first, pick classes pruning the rest.
#include "core/planners/quasi_online/arrival_orders.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace jp {
namespace {

// Thesis §3-3-2's example with §1-1-3's convention (class 1 is picked first): oat flakes 4,
// washing detergent 2, bananas 1. Oats are two or more classes above both, so they come last;
// bananas and detergent (one apart) may swap: six orders become two.
TEST(ArrivalOrders, PickClassesPruneTheOatsBananasDetergentTreeFromSixOrdersToTwo) {
  enum { kOats, kBananas, kDetergent };
  const std::vector<int> classes = {4, 1, 2};
  const std::vector<int> unclassed = {0, 0, 0};
  const std::vector<int> units = {kOats, kBananas, kDetergent};
  EXPECT_EQ(CountArrivalOrders(unclassed, units, 1000), 6);
  EXPECT_EQ(CountArrivalOrders(classes, units, 1000), 2);
  const std::vector<ArrivalOrder> orders = ArrivalOrders(classes, {}, units, 100, 3, 1);
  ASSERT_EQ(orders.size(), 2u);
  EXPECT_EQ(orders[0], (ArrivalOrder{kBananas, kDetergent, kOats}));
  EXPECT_EQ(orders[1], (ArrivalOrder{kDetergent, kBananas, kOats}));
  EXPECT_EQ(ArrivalOrders(unclassed, {}, units, 100, 3, 1).size(), 6u);
}

TEST(ArrivalOrders, ClassesTwoApartKeepTheirOrderOneApartSwap) {
  EXPECT_FALSE(MayArriveBefore(3, 1));
  EXPECT_TRUE(MayArriveBefore(2, 1));
  EXPECT_TRUE(MayArriveBefore(1, 3));
  EXPECT_TRUE(MayArriveBefore(5, 0));  // unclassed units constrain nothing
  EXPECT_TRUE(MayArriveBefore(0, 1));
}

TEST(ArrivalOrders, LookaheadComesFirstAndRepeatedTypesGiveDistinctOrders) {
  const std::vector<int> unclassed = {0, 0, 0};
  // Two units of type 0 and one of type 1: three distinct orders, not 3! = 6.
  const std::vector<int> rest = {0, 0, 1};
  EXPECT_EQ(CountArrivalOrders(unclassed, rest, 1000), 3);
  const std::vector<ArrivalOrder> orders =
      ArrivalOrders(unclassed, std::vector<int>{2}, rest, 10, 3, 1);
  ASSERT_EQ(orders.size(), 3u);
  for (const ArrivalOrder& o : orders) {
    ASSERT_EQ(o.size(), 4u);
    EXPECT_EQ(o.front(), 2);
  }
}

TEST(ArrivalOrders, LargeSetsAreSampledDeterministicallyWithinTheClasses) {
  std::vector<int> classes(10), rest(10);
  for (int t = 0; t < 10; ++t) {
    classes[t] = 1 + t / 2;  // 1 1 2 2 3 3 4 4 5 5
    rest[t] = t;
  }
  EXPECT_EQ(CountArrivalOrders(classes, rest, 10), 10);  // capped
  const std::vector<ArrivalOrder> a = ArrivalOrders(classes, {}, rest, 8, 10, 42);
  const std::vector<ArrivalOrder> b = ArrivalOrders(classes, {}, rest, 8, 10, 42);
  EXPECT_EQ(a, b);
  ASSERT_FALSE(a.empty());
  for (const ArrivalOrder& o : a) {
    ASSERT_EQ(o.size(), 10u);
    for (std::size_t i = 0; i < o.size(); ++i) {
      for (std::size_t j = i + 1; j < o.size(); ++j) {
        EXPECT_TRUE(MayArriveBefore(classes[o[i]], classes[o[j]])) << i << " " << j;
      }
    }
  }
  // A shorter window samples prefixes only.
  for (const ArrivalOrder& o : ArrivalOrders(classes, {}, rest, 8, 4, 42)) EXPECT_EQ(o.size(), 4u);
}

}  // namespace
}  // namespace jp
