// The arrival orders the policy tree branches over (thesis 002, §3-3): the `lookahead` units,
// known, come first in their order; the rest may come in any order the pick classes allow (the
// semi-deterministic tree, §3-3-2, with §1-1-3's convention: class 1 is picked first and lies
// lowest; classes one apart, or equal, may swap; two or more apart keep their order; class 0 is
// unconstrained). A unit is named by its item type (an index into the instance's items).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace jp {

using ArrivalOrder = std::vector<int>;  // item types, in arrival order

// May a unit of `next_class` arrive while a unit of `waiting_class` has not? False when the
// waiting one must come first (both classed, waiting_class <= next_class - 2).
inline bool MayArriveBefore(int next_class, int waiting_class) {
  return next_class == 0 || waiting_class == 0 || waiting_class > next_class - 2;
}

// Distinct orders of the multiset `rest` (item types) that the classes allow (`pick_class` per
// item type), counted up to `cap` (the count stops there: the tree is factorial).
std::int64_t CountArrivalOrders(std::span<const int> pick_class, std::span<const int> rest,
                                std::int64_t cap);

// The orders the tree searches: `known` then `length` units of `rest` in an order the classes
// allow. Every such order of all of `rest` (distinct, lexicographic by type) when `length` is
// rest.size() and there are at most `max_orders`; otherwise `max_orders` sampled ones,
// deterministic for `seed` (each next unit drawn uniformly among those the classes allow next;
// duplicates dropped, so possibly fewer).
std::vector<ArrivalOrder> ArrivalOrders(std::span<const int> pick_class, std::span<const int> known,
                                        std::span<const int> rest, int max_orders,
                                        std::size_t length, std::uint64_t seed);

}  // namespace jp
