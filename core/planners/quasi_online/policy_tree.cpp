#include "core/planners/quasi_online/policy_tree.h"

#include <algorithm>

namespace jp {

QuasiOnlineOracle::QuasiOnlineOracle(const std::vector<ItemType>& item_types,
                                     const HeightmapRules& heightmap_rules, bool strict_filter)
    : items(&item_types), rules(heightmap_rules), strict(strict_filter) {
  for (const ItemType& item : item_types) sets.push_back(OrientationSets(item));
}

std::optional<PlacementCandidate> QuasiOnlineOracle::Place(const HeightmapBin& bin,
                                                           int type) const {
  return PackWithFallback(bin, sets[type], FilterIndex(type), Weight(type), rules);
}

std::optional<PlacementCandidate> QuasiOnlineOracle::Place(
    const HeightmapBin& bin, int type, std::chrono::steady_clock::time_point deadline,
    bool& out_of_time) const {
  return PackWithFallback(bin, sets[type], FilterIndex(type), Weight(type), rules, deadline,
                          out_of_time);
}

bool QuasiOnlineOracle::Admits(const HeightmapBin& bin, int type, const Box& box) const {
  const Dims& size = bin.grid.bin();
  const Box reservation = ReservationIn(bin, box);  // inside the bin and apart, with a buffer
  if (reservation.lo.x < 0 || reservation.lo.y < 0 || box.lo.z < 0 || reservation.hi.x > size[0] ||
      reservation.hi.y > size[1] || box.hi.z > size[2]) {
    return false;
  }
  if (bin.contents.weight() + Weight(type) > rules.max_weight) return false;
  if (bin.contents.Collides(reservation)) return false;
  if (bin.contents.SupportFraction(box) < rules.min_support) return false;
  return bin.stability.Admits(box, FilterIndex(type));
}

Plan PlanOf(std::vector<PlannedUnit> units) {
  for (std::size_t i = 0; i < units.size(); ++i) {
    units[i].below.clear();
    for (std::size_t j = 0; j < units.size(); ++j) {
      if (j != i && units[j].box.lo.z < units[i].box.lo.z &&
          FootprintOverlap(units[j].box, units[i].box) > 0) {
        units[i].below.push_back(static_cast<int>(j));
      }
    }
  }
  return {std::move(units)};
}

std::optional<Plan> OfflinePack(const QuasiOnlineOracle& oracle, const HeightmapBin& state,
                                std::span<const PlannedUnit> prefix,
                                std::span<const int> sequence) {
  bool out_of_time = false;
  return OfflinePack(oracle, state, prefix, sequence, std::chrono::steady_clock::time_point::max(),
                     out_of_time);
}

std::optional<Plan> OfflinePack(const QuasiOnlineOracle& oracle, const HeightmapBin& state,
                                std::span<const PlannedUnit> prefix, std::span<const int> sequence,
                                std::chrono::steady_clock::time_point deadline, bool& out_of_time) {
  out_of_time = false;
  HeightmapBin bin = state;
  std::vector<PlannedUnit> units(prefix.begin(), prefix.end());
  for (int type : sequence) {
    std::optional<PlacementCandidate> p = oracle.Place(bin, type, deadline, out_of_time);
    if (!p) return std::nullopt;
    const Box box = BoxAt(p->at, p->size);
    PlaceInHeightmapBin(bin, box, oracle.FilterIndex(type), oracle.Weight(type));
    units.push_back({type, box, p->support, {}});
  }
  return PlanOf(std::move(units));
}

PlanView FreshView(const std::vector<Plan>& pool, int plan) {
  return {plan, std::vector<char>(pool[plan].units.size(), 0)};
}

namespace {

bool Ready(const Plan& plan, const PlanView& view, int unit) {
  if (view.packed[unit]) return false;
  for (int b : plan.units[unit].below) {
    if (!view.packed[b]) return false;
  }
  return true;
}

}  // namespace

std::vector<Box> NextLocations(const Plan& plan, const PlanView& view, int type) {
  std::vector<Box> out;
  for (std::size_t u = 0; u < plan.units.size(); ++u) {
    if (plan.units[u].type == type && Ready(plan, view, static_cast<int>(u))) {
      out.push_back(plan.units[u].box);
    }
  }
  return out;
}

bool Advance(const Plan& plan, PlanView& view, int type, const Box& at) {
  for (std::size_t u = 0; u < plan.units.size(); ++u) {
    if (plan.units[u].type == type && plan.units[u].box == at) {
      if (!Ready(plan, view, static_cast<int>(u))) return false;
      view.packed[u] = 1;
      return true;
    }
  }
  return false;
}

bool Unconstrained(const Plan& plan, const PlanView& view, std::span<const int> rest) {
  std::map<int, int> missing;
  for (int t : rest) ++missing[t];
  for (std::size_t u = 0; u < plan.units.size(); ++u) {
    if (view.packed[u]) continue;
    for (int b : plan.units[u].below) {
      if (!view.packed[b]) return false;
    }
    --missing[plan.units[u].type];
  }
  return std::all_of(missing.begin(), missing.end(), [](const auto& m) { return m.second <= 0; });
}

std::vector<std::pair<Box, int>> LocationsByPlans(const std::vector<Plan>& pool,
                                                  std::span<const PlanView> views, int type) {
  std::vector<std::pair<Box, int>> out;
  for (const PlanView& view : views) {
    for (const Box& box : NextLocations(pool[view.plan], view, type)) {
      auto known =
          std::find_if(out.begin(), out.end(), [&](const auto& l) { return l.first == box; });
      if (known == out.end()) {
        out.push_back({box, 1});
      } else {
        ++known->second;
      }
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return out;
}

PolicyTree::PolicyTree(const QuasiOnlineOracle& oracle, std::vector<Plan> pool, TreeBudget budget)
    : oracle_(oracle), pool_(std::move(pool)), budget_(budget) {}

bool PolicyTree::Consistent(int plan, std::span<const PlannedUnit> prefix, PlanView& view) const {
  view = FreshView(pool_, plan);
  for (const PlannedUnit& u : prefix) {
    if (!Advance(pool_[plan], view, u.type, u.box)) return false;
  }
  return true;
}

PolicyTree::Key PolicyTree::KeyOf(std::span<const PlannedUnit> prefix) const {
  Key key;
  for (const PlannedUnit& u : prefix) {
    key.emplace_back(u.type, u.box.lo.x, u.box.lo.y, u.box.lo.z, u.box.hi.x, u.box.hi.y,
                     u.box.hi.z);
  }
  std::sort(key.begin(), key.end());
  return key;
}

TreeOutcome PolicyTree::Search(const HeightmapBin& state, int first, const PlacementCandidate& at,
                               const std::vector<ArrivalOrder>& orders) {
  covered_ = 0;
  const Box box = BoxAt(at.at, at.size);
  if (!oracle_.Admits(state, first, box)) return TreeOutcome::kFailure;
  std::vector<PlanView> views;
  for (int p = 0; p < static_cast<int>(pool_.size()); ++p) {
    PlanView view = FreshView(pool_, p);
    if (Advance(pool_[p], view, first, box)) views.push_back(std::move(view));
  }
  HeightmapBin child = state;
  PlaceInHeightmapBin(child, box, oracle_.FilterIndex(first), oracle_.Weight(first));
  std::vector<PlannedUnit> prefix{{first, box, at.support, {}}};
  std::vector<std::span<const int>> suffixes;
  for (const ArrivalOrder& order : orders) {
    if (!order.empty() && order.front() == first) suffixes.push_back(std::span(order).subspan(1));
  }
  const Node node = Recurse(child, prefix, std::move(views), pool_.size(), suffixes);
  covered_ = node.covered;
  return node.outcome;
}

PolicyTree::Node PolicyTree::Recurse(const HeightmapBin& state, std::vector<PlannedUnit>& prefix,
                                     std::vector<PlanView> views, std::size_t known,
                                     const std::vector<std::span<const int>>& suffixes) {
  ++nodes_;
  if (std::chrono::steady_clock::now() > budget_.deadline) return {TreeOutcome::kOutOfBudget, 0};
  const Key key = KeyOf(prefix);
  if (auto m = memo_.find(key); m != memo_.end()) {
    if (m->second.outcome == TreeOutcome::kSuccess) return {m->second.outcome, suffixes.size()};
    return {m->second.outcome, std::min(m->second.covered, suffixes.size())};
  }
  auto done = [&](Node node) {
    memo_.emplace(key, node);
    return node;
  };
  // Plans added to the pool below a sibling are compatible here too if they keep this prefix
  // (line 13: they were added to every ancestor).
  auto extend = [&] {
    for (; known < pool_.size(); ++known) {
      PlanView view;
      if (Consistent(static_cast<int>(known), prefix, view)) views.push_back(std::move(view));
    }
  };
  extend();
  std::vector<int> firsts;
  std::size_t covered = 0;  // complete orders, then the groups of the children that succeed
  for (std::span<const int> s : suffixes) {
    if (s.empty()) ++covered;
    if (!s.empty() && std::find(firsts.begin(), firsts.end(), s.front()) == firsts.end()) {
      firsts.push_back(s.front());
    }
  }
  if (firsts.empty()) return done({TreeOutcome::kSuccess, suffixes.size()});
  for (const PlanView& view : views) {  // line 3
    if (std::all_of(suffixes.begin(), suffixes.end(), [&](std::span<const int> s) {
          return Unconstrained(pool_[view.plan], view, s);
        })) {
      return done({TreeOutcome::kSuccess, suffixes.size()});
    }
  }
  // Line 4, with two changes: a child whose replanning fails is retried once after its
  // siblings, whose plans (line 13) may place it (Algorithm 3 as written fails at once); and a
  // child failing its retry does not stop its siblings, so the node counts the orders it packs.
  std::vector<int> deferred;
  bool failed = false;
  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<int> children = pass == 0 ? firsts : std::move(deferred);
    deferred.clear();
    for (int next : children) {
      const Node child = Child(state, prefix, views, known, suffixes, next);
      if (child.outcome == TreeOutcome::kOutOfBudget) return {child.outcome, covered};
      if (child.outcome == TreeOutcome::kFailure && pass == 0) {
        deferred.push_back(next);
        continue;
      }
      if (child.outcome == TreeOutcome::kFailure) failed = true;  // line 16
      covered += child.covered;
    }
    if (deferred.empty()) break;
  }
  return done({failed ? TreeOutcome::kFailure : TreeOutcome::kSuccess, covered});
}

PolicyTree::Node PolicyTree::Child(const HeightmapBin& state, std::vector<PlannedUnit>& prefix,
                                   std::vector<PlanView>& views, std::size_t& known,
                                   const std::vector<std::span<const int>>& suffixes, int next) {
  for (; known < pool_.size(); ++known) {
    PlanView view;
    if (Consistent(static_cast<int>(known), prefix, view)) views.push_back(std::move(view));
  }
  std::optional<std::pair<Box, double>> at;
  std::vector<PlanView> child_views;
  for (const auto& [box, count] : LocationsByPlans(pool_, views, next)) {  // line 6
    if (!oracle_.Admits(state, next, box)) continue;
    for (const PlanView& view : views) {  // line 7
      PlanView child = view;
      if (Advance(pool_[view.plan], child, next, box)) child_views.push_back(std::move(child));
    }
    at = {box, state.contents.SupportFraction(box)};
    break;
  }
  if (!at) {  // lines 9-13: replan with the oracle, the first order through this child
    if (planner_calls_ >= budget_.max_planner_calls) return {TreeOutcome::kOutOfBudget, 0};
    ++planner_calls_;
    std::span<const int> order =
        *std::find_if(suffixes.begin(), suffixes.end(),
                      [&](std::span<const int> s) { return !s.empty() && s.front() == next; });
    bool out_of_time = false;
    std::optional<Plan> plan =
        OfflinePack(oracle_, state, prefix, order, budget_.deadline, out_of_time);
    if (out_of_time) return {TreeOutcome::kOutOfBudget, 0};
    if (!plan) return {TreeOutcome::kFailure, 0};
    pool_.push_back(std::move(*plan));  // the parent's later children see it (`known`)
    const PlannedUnit& placed = pool_.back().units[prefix.size()];
    at = {placed.box, placed.support};
    PlanView view;
    Consistent(static_cast<int>(pool_.size()) - 1, prefix, view);
    Advance(pool_.back(), view, next, placed.box);
    child_views.push_back(std::move(view));
  }
  HeightmapBin child = state;
  PlaceInHeightmapBin(child, at->first, oracle_.FilterIndex(next), oracle_.Weight(next));
  std::vector<std::span<const int>> child_suffixes;
  for (std::span<const int> s : suffixes) {
    if (!s.empty() && s.front() == next) child_suffixes.push_back(s.subspan(1));
  }
  prefix.push_back({next, at->first, at->second, {}});
  const Node outcome = Recurse(child, prefix, std::move(child_views), pool_.size(), child_suffixes);
  prefix.pop_back();
  return outcome;
}

}  // namespace jp
