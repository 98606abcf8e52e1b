#include "core/planners/quasi_online/arrival_orders.h"

#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <set>

namespace jp {

namespace {

// Remaining units per type (types ascending), the state of the enumeration.
using Counts = std::map<int, int>;

Counts CountsOf(std::span<const int> units) {
  Counts counts;
  for (int t : units) ++counts[t];
  return counts;
}

// The lowest class among the remaining classed units (kMaxPickClass + 2 when none): a unit
// may come next when its class is at most one above it (MayArriveBefore against every other).
int LowestClass(std::span<const int> pick_class, const Counts& counts) {
  int lowest = std::numeric_limits<int>::max();
  for (const auto& [type, n] : counts) {
    if (n > 0 && pick_class[type] > 0) lowest = std::min(lowest, pick_class[type]);
  }
  return lowest;
}

bool Eligible(std::span<const int> pick_class, int lowest, int type) {
  return MayArriveBefore(pick_class[type], lowest == std::numeric_limits<int>::max() ? 0 : lowest);
}

// Depth-first over distinct orders; `visit` returns false to stop.
template <class Visit>
bool Enumerate(std::span<const int> pick_class, Counts& counts, ArrivalOrder& prefix,
               std::size_t total, Visit& visit) {
  if (prefix.size() == total) return visit(prefix);
  const int lowest = LowestClass(pick_class, counts);
  for (auto& [type, n] : counts) {
    if (n == 0 || !Eligible(pick_class, lowest, type)) continue;
    --n;
    prefix.push_back(type);
    const bool go_on = Enumerate(pick_class, counts, prefix, total, visit);
    prefix.pop_back();
    ++n;
    if (!go_on) return false;
  }
  return true;
}

}  // namespace

std::int64_t CountArrivalOrders(std::span<const int> pick_class, std::span<const int> rest,
                                std::int64_t cap) {
  Counts counts = CountsOf(rest);
  ArrivalOrder prefix;
  std::int64_t n = 0;
  auto visit = [&](const ArrivalOrder&) { return ++n < cap; };
  Enumerate(pick_class, counts, prefix, rest.size(), visit);
  return n;
}

std::vector<ArrivalOrder> ArrivalOrders(std::span<const int> pick_class, std::span<const int> known,
                                        std::span<const int> rest, int max_orders,
                                        std::size_t length, std::uint64_t seed) {
  std::vector<ArrivalOrder> out;
  if (max_orders <= 0) return out;
  length = std::min(length, rest.size());
  auto with_known = [&](const ArrivalOrder& tail) {
    ArrivalOrder order(known.begin(), known.end());
    order.insert(order.end(), tail.begin(), tail.end());
    return order;
  };
  if (length == rest.size() && CountArrivalOrders(pick_class, rest, max_orders + 1) <= max_orders) {
    Counts counts = CountsOf(rest);
    ArrivalOrder prefix;
    auto visit = [&](const ArrivalOrder& order) {
      out.push_back(with_known(order));
      return true;
    };
    Enumerate(pick_class, counts, prefix, rest.size(), visit);
    return out;
  }
  std::mt19937_64 rng(seed);
  std::set<ArrivalOrder> seen;
  for (int s = 0; s < max_orders; ++s) {
    Counts counts = CountsOf(rest);
    ArrivalOrder order;
    while (order.size() < length) {
      std::vector<int> eligible;
      const int lowest = LowestClass(pick_class, counts);
      for (const auto& [type, n] : counts) {
        if (n > 0 && Eligible(pick_class, lowest, type)) eligible.insert(eligible.end(), n, type);
      }
      // Classes form a total preorder, so some remaining unit is always eligible.
      const int type =
          eligible[std::uniform_int_distribution<std::size_t>(0, eligible.size() - 1)(rng)];
      --counts[type];
      order.push_back(type);
    }
    if (seen.insert(order).second) out.push_back(with_known(order));
  }
  return out;
}

}  // namespace jp
