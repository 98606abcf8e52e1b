// The policy tree of QOP-Recurse (thesis 002, Appendix A, Algorithm 3; §2-3-4): a node is a
// packed prefix (which item went where, in arrival order), its children the items that may
// arrive next; each node keeps the plans compatible with its prefix. A plan is the oracle's
// complete packing of one arrival order from the committed bin; it stays usable for every other
// order that respects its on-top-of DAG (a unit may come only after every unit under its
// footprint). The oracle is heightmap minimization (core/planners/heightmap/search.h).
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <tuple>
#include <vector>

#include "core/model/instance.h"
#include "core/planners/heightmap/search.h"
#include "core/planners/quasi_online/arrival_orders.h"

namespace jp {

// The offline oracle for one bin: Algorithm 6's orientation sets per item type, then the
// heightmap search (PackWithFallback) with the order's rules.
struct QuasiOnlineOracle {
  const std::vector<ItemType>* items = nullptr;
  std::vector<std::vector<std::vector<Dims>>> sets;  // OrientationSets per item type
  HeightmapRules rules;
  bool strict = false;  // the filter reads item indices (StabilityContext::strict)

  QuasiOnlineOracle(const std::vector<ItemType>& item_types, const HeightmapRules& rules,
                    bool strict);
  int FilterIndex(int type) const { return strict ? type : 0; }
  double Weight(int type) const { return (*items)[type].weight; }
  std::optional<PlacementCandidate> Place(const HeightmapBin& bin, int type) const;
  // The same, stopping past `deadline` (then nullopt with `out_of_time` set).
  std::optional<PlacementCandidate> Place(const HeightmapBin& bin, int type,
                                          std::chrono::steady_clock::time_point deadline,
                                          bool& out_of_time) const;
  // Whether `box` may take a unit of `type` now: inside the bin, free, supported, admitted by
  // the filter and within the bin's weight.
  bool Admits(const HeightmapBin& bin, int type, const Box& box) const;
};

struct PlannedUnit {
  int type = 0;
  Box box;
  double support = 1;
  std::vector<int> below;  // units of the plan under this one's footprint: they come first
};

// Units in the order the oracle placed them; edges `below` point to earlier units.
struct Plan {
  std::vector<PlannedUnit> units;
};

// Builds a plan's DAG from its boxes: u is below v when their footprints overlap and u is lower.
Plan PlanOf(std::vector<PlannedUnit> units);

// Offline-Pack: the units of `sequence`, in that order, by the oracle from `state`; the plan
// starts with `prefix` (units already in `state`, kept where they are). Nullopt when a unit
// finds no place ("failure").
std::optional<Plan> OfflinePack(const QuasiOnlineOracle& oracle, const HeightmapBin& state,
                                std::span<const PlannedUnit> prefix, std::span<const int> sequence);
// The same within a wall deadline, checked inside each unit's search: past it, nullopt with
// `out_of_time` set (not a failure: the sequence may well pack).
std::optional<Plan> OfflinePack(const QuasiOnlineOracle& oracle, const HeightmapBin& state,
                                std::span<const PlannedUnit> prefix, std::span<const int> sequence,
                                std::chrono::steady_clock::time_point deadline, bool& out_of_time);

// A plan as seen from a node: which of its units the node's prefix has packed.
struct PlanView {
  int plan = 0;
  std::vector<char> packed;
};
PlanView FreshView(const std::vector<Plan>& pool, int plan);
// Where the plan would put a unit of `type` next: its unpacked units of that type whose `below`
// are all packed (the plan is compatible with the prefix followed by `type`).
std::vector<Box> NextLocations(const Plan& plan, const PlanView& view, int type);
// Packs the plan's unit of `type` at `at`; false if the plan is not compatible with that.
bool Advance(const Plan& plan, PlanView& view, int type, const Box& at);
// Algorithm 3, line 3: the subgraph the unpacked units induce has no edges (so every order of
// them is compatible) and they include every unit of `rest`.
bool Unconstrained(const Plan& plan, const PlanView& view, std::span<const int> rest);

// Locations for a unit of `type` arriving next, with the number of plans compatible with each,
// most plans first (ties: the order they are met in the pool).
std::vector<std::pair<Box, int>> LocationsByPlans(const std::vector<Plan>& pool,
                                                  std::span<const PlanView> views, int type);

enum class TreeOutcome { kSuccess, kFailure, kOutOfBudget };

struct TreeBudget {
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  std::int64_t max_planner_calls = 1000;  // OfflinePack calls, the deterministic bound
};

// One search: QOP-Recurse below a root placement, with its own plan pool (seeded with plans
// compatible with the committed bin) and memo (node outcome by packed prefix).
class PolicyTree {
 public:
  PolicyTree(const QuasiOnlineOracle& oracle, std::vector<Plan> pool, TreeBudget budget);

  // Every order in `orders` (each starts with `first`) packs completely when `first` goes to
  // `at` in `state` and each later unit to the location compatible with the most plans
  // (replanning with the oracle when none is)?
  TreeOutcome Search(const HeightmapBin& state, int first, const PlacementCandidate& at,
                     const std::vector<ArrivalOrder>& orders);
  // How many of the last Search's orders (those starting with `first`) the tree packs: all on
  // success; on failure the ones under children that succeeded (a failing node still searches
  // its other children to count them). A failure met through the memo from another ordering of
  // the same prefix counts what it counted there, at most this node's orders: an estimate.
  std::size_t covered() const { return covered_; }

  const std::vector<Plan>& pool() const { return pool_; }
  std::vector<Plan> TakePool() { return std::move(pool_); }
  std::int64_t planner_calls() const { return planner_calls_; }
  std::int64_t nodes() const { return nodes_; }

 private:
  using Key = std::vector<std::tuple<int, Length, Length, Length, Length, Length, Length>>;
  struct Node {
    TreeOutcome outcome = TreeOutcome::kFailure;
    std::size_t covered = 0;  // suffixes of the node's orders it packs
  };
  Node Recurse(const HeightmapBin& state, std::vector<PlannedUnit>& prefix,
               std::vector<PlanView> views, std::size_t known,
               const std::vector<std::span<const int>>& suffixes);
  // One child of a node (lines 5-15): its location, its plans, its subtree.
  Node Child(const HeightmapBin& state, std::vector<PlannedUnit>& prefix,
             std::vector<PlanView>& views, std::size_t& known,
             const std::vector<std::span<const int>>& suffixes, int next);
  bool Consistent(int plan, std::span<const PlannedUnit> prefix, PlanView& view) const;
  Key KeyOf(std::span<const PlannedUnit> prefix) const;

  const QuasiOnlineOracle& oracle_;
  std::vector<Plan> pool_;
  TreeBudget budget_;
  std::map<Key, Node> memo_;
  std::size_t covered_ = 0;
  std::int64_t planner_calls_ = 0;
  std::int64_t nodes_ = 0;
};

}  // namespace jp
