// The quasi-online planner: each Propose runs QOP-Recurse (policy_tree.h) over the arrival
// orders still possible (arrival_orders.h) for a few candidate first placements and proposes
// the first whose tree packs every order; Commit only records (a restart replays it).
//
// Bounds on the work, all deterministic but the wall budget:
// - the tree covers the units the bin is expected to take: the window's rest, else everything
//   still to come when its volume fits the bin's free volume, else as many as the oracle fits
//   along the first order;
// - all orders when there are at most kEnumeratedOrders, else kSampledOrders sampled ones
//   (seeded by the bin's state, so the same state samples the same orders);
// - at most kMaxPlannerCalls oracle plans per candidate, and the wall budget per decision:
//   when either runs out before a candidate's tree is searched, the oracle's own placement is
//   proposed and counted as a fallback.
#include "core/planners/quasi_online/quasi_online.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "core/planners/heightmap/search.h"
#include "core/planners/online_bins.h"
#include "core/planners/quasi_online/arrival_orders.h"
#include "core/planners/quasi_online/policy_tree.h"

namespace jp {

namespace {

constexpr int kEnumeratedOrders = 120;  // 5!: every order of six units after a lookahead
constexpr int kSampledOrders = 24;
constexpr std::int64_t kMaxPlannerCalls = 400;
constexpr std::size_t kMaxCarriedPlans = 256;  // plans kept from one decision to the next
constexpr std::size_t kMaxTreeUnits = 40;      // next arrivals a tree covers at most

Length ResolutionFor(const Instance& instance, const HeightmapParams& params) {
  if (params.resolution > 0) return params.resolution;
  std::vector<Dims> sizes;
  for (const ItemType& item : instance.items()) sizes.push_back(item.size);
  return AutoResolution(instance.bin().size, sizes);
}

std::uint64_t Mix(std::uint64_t h, std::uint64_t v) {
  return (h ^ v) * 0x100000001b3ull + 0x9e3779b97f4a7c15ull;
}

// A bin's heightmap and how many units it holds (the sliding window).
struct WindowBin : HeightmapBin {
  int units = 0;
};

class QuasiOnline final : public OnlineBins<WindowBin, QuasiOnlinePlanner> {
 public:
  QuasiOnline(const StabilityContext& stability, const Params& params)
      : OnlineBins(&stability),
        context_(stability),
        items_(stability.instance().items()),
        params_(params.quasi_online),
        threads_(std::max(1, params.threads)),
        resolution_(ResolutionFor(stability.instance(), params.heightmap)),
        oracle_(items_,
                {{params.heightmap.c, params.heightmap.beta},
                 params.heightmap.candidates,
                 stability.instance().options().min_support,
                 stability.instance().bin().max_weight},
                stability.strict()) {
    for (const ItemType& item : items_) pick_class_.push_back(item.pick_class);
  }

  int OpenBin() override {
    for (Bin& b : bins_) b.open = false;  // one bin open at a time
    pool_.clear();
    return Open({NewHeightmapBin(context_.instance().bin(), resolution_, &context_,
                                 context_.instance().options().buffer)});
  }

  std::optional<OnlinePlacement> Propose(const ItemType& item, std::span<const ItemType> lookahead,
                                         std::span<const ItemType> still_to_come) const override {
    const auto start = std::chrono::steady_clock::now();
    std::optional<OnlinePlacement> out = Decide(item, lookahead, still_to_come, start);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ++stats_.decisions;
    stats_.total_decision_ms += ms;
    stats_.max_decision_ms = std::max(stats_.max_decision_ms, ms);
    return out;
  }

  void Commit(const ItemType& item, const OnlinePlacement& p) override {
    Bin& bin = bins_.at(p.bin);
    const int type = TypeOf(item);
    const Box box = BoxAt(p.at, p.size);
    PlaceInHeightmapBin(bin.state, box, oracle_.FilterIndex(std::max(type, 0)), item.weight);
    ++bin.state.units;
    // Plans stay usable if they put this unit here with nothing of theirs under it unpacked.
    std::vector<Plan> kept;
    for (Plan& plan : pool_) {
      PlanView view = FreshView(pool_, static_cast<int>(&plan - pool_.data()));
      if (!Advance(plan, view, type, box)) continue;
      std::vector<PlannedUnit> rest;
      for (std::size_t u = 0; u < plan.units.size(); ++u) {
        if (!view.packed[u]) rest.push_back(plan.units[u]);
      }
      kept.push_back(PlanOf(std::move(rest)));
    }
    if (kept.size() > kMaxCarriedPlans) kept.resize(kMaxCarriedPlans);
    pool_ = std::move(kept);
  }

  const FreeSpace* Space(int) const override { return nullptr; }
  QuasiOnlineStats Stats() const override { return stats_; }

 private:
  // The item type: by address when it is one of the instance's items, else the first type
  // with the same sku and size (lists built by the caller hold copies).
  int TypeOf(const ItemType& item) const {
    if (!items_.empty() && &item >= items_.data() && &item < items_.data() + items_.size()) {
      return static_cast<int>(&item - items_.data());
    }
    for (std::size_t t = 0; t < items_.size(); ++t) {
      if (items_[t].sku == item.sku && items_[t].size == item.size) return static_cast<int>(t);
    }
    return -1;
  }

  struct CandidateResult {
    TreeOutcome outcome = TreeOutcome::kFailure;
    std::vector<Plan> pool;
    std::int64_t planner_calls = 0;
    std::size_t covered = 0;  // orders the tree packs
  };

  std::optional<OnlinePlacement> Decide(const ItemType& item, std::span<const ItemType> lookahead,
                                        std::span<const ItemType> still_to_come,
                                        std::chrono::steady_clock::time_point start) const {
    const auto deadline = start + params_.decision_budget;
    const int type = TypeOf(item);
    if (type < 0) return std::nullopt;
    int open = -1;
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      if (bins_[b].open) open = static_cast<int>(b);
    }
    if (open < 0) return std::nullopt;
    const Bin& bin = bins_[open];
    if (params_.window_units > 0 && bin.state.units >= params_.window_units) return std::nullopt;
    auto placement = [&](const PlacementCandidate& c) {
      return OnlinePlacement{open, c.at, c.size, c.support};
    };
    const std::optional<PlacementCandidate> oracle = oracle_.Place(bin.state, type);

    // The units that may still come: the catalogue (the lookahead in it, or added).
    std::vector<int> rest;
    for (const ItemType& t : still_to_come) {
      const int k = TypeOf(t);
      if (k >= 0) {
        rest.insert(rest.end(), static_cast<std::size_t>(std::max<std::int64_t>(0, t.quantity)), k);
      }
    }
    std::vector<int> known;
    for (const ItemType& t : lookahead) {
      const int k = TypeOf(t);
      if (k < 0) continue;
      known.push_back(k);
      if (auto it = std::find(rest.begin(), rest.end(), k); it != rest.end()) rest.erase(it);
    }

    // How many next arrivals the tree covers.
    std::size_t depth = std::min(known.size() + rest.size(), kMaxTreeUnits);
    if (params_.window_units > 0) {
      depth = std::min<std::size_t>(depth, params_.window_units - bin.state.units - 1);
    } else {
      Volume volume = VolumeOf(item.size);
      for (int t : known) volume += VolumeOf(items_[t].size);
      for (int t : rest) volume += VolumeOf(items_[t].size);
      for (const Box& b : bin.state.contents.boxes()) {
        volume += VolumeOf(b);
      }
      if (volume > VolumeOf(context_.instance().bin().size)) {
        ArrivalOrder along = known;
        along.insert(along.end(), rest.begin(), rest.end());
        along.resize(depth);
        depth = FitAlong(bin.state, type, along, deadline);
      }
    }
    known.resize(std::min(known.size(), depth));
    const std::size_t tail = depth - known.size();
    const bool every_order =
        rest.size() == tail &&
        CountArrivalOrders(pick_class_, rest, kEnumeratedOrders + 1) <= kEnumeratedOrders;
    std::vector<ArrivalOrder> full =
        ArrivalOrders(pick_class_, known, rest, every_order ? kEnumeratedOrders : kSampledOrders,
                      tail, Seed(bin, type));
    std::vector<ArrivalOrder> orders;
    for (ArrivalOrder& o : full) {
      o.insert(o.begin(), type);
      if (std::find(orders.begin(), orders.end(), o) == orders.end()) orders.push_back(o);
    }
    if (orders.empty()) orders.push_back({type});

    // Candidate first placements: by the plans carried over (most plans first), the oracle's,
    // the oracle's offline order of the whole tree's units (x on the floor of its plan), and
    // the best position in each orientation.
    std::vector<PlacementCandidate> candidates;
    auto add = [&](const PlacementCandidate& c) {
      // A carried plan's location is checked against the bin as it stands.
      if (!oracle_.Admits(bin.state, type, BoxAt(c.at, c.size))) return;
      for (const PlacementCandidate& k : candidates) {
        if (k.at == c.at && k.size == c.size) return;
      }
      candidates.push_back(c);
    };
    std::vector<PlanView> views;
    for (int p = 0; p < static_cast<int>(pool_.size()); ++p) views.push_back(FreshView(pool_, p));
    for (const auto& [box, count] : LocationsByPlans(pool_, views, type)) {
      add({box.lo,
           {box.hi.x - box.lo.x, box.hi.y - box.lo.y, box.hi.z - box.lo.z},
           bin.state.contents.SupportFraction(box)});
    }
    if (oracle) add(*oracle);
    std::vector<Plan> pool = pool_;
    if (std::optional<Plan> sorted = SortedPlan(bin.state, orders.front(), deadline)) {
      for (const PlannedUnit& u : sorted->units) {
        if (u.type == type && u.below.empty()) {
          add({u.box.lo,
               {u.box.hi.x - u.box.lo.x, u.box.hi.y - u.box.lo.y, u.box.hi.z - u.box.lo.z},
               u.support});
          break;
        }
      }
      pool.push_back(std::move(*sorted));
    }
    for (const std::vector<Dims>& set : oracle_.sets[type]) {
      for (const Dims& d : set) {
        if (auto c = PackOneItem(bin.state, std::span(&d, 1), oracle_.FilterIndex(type),
                                 item.weight, oracle_.rules)) {
          add(*c);
        }
      }
    }
    if (candidates.empty()) return std::nullopt;  // it fits nowhere in this bin

    if (params_.decision_budget.count() <= 0) {  // no time to search: the oracle alone
      ++stats_.fallbacks;
      return oracle ? std::optional(placement(*oracle)) : std::nullopt;
    }
    const TreeBudget budget{deadline, kMaxPlannerCalls};
    std::vector<CandidateResult> results(candidates.size());
    auto evaluate = [&](std::size_t c) {
      PolicyTree tree(oracle_, pool, budget);
      results[c].outcome = tree.Search(bin.state, type, candidates[c], orders);
      results[c].planner_calls = tree.planner_calls();
      results[c].covered = tree.covered();
      results[c].pool = tree.TakePool();
    };
    std::optional<std::size_t> chosen;
    bool out_of_budget = false;
    for (std::size_t wave = 0; wave < candidates.size() && !chosen && !out_of_budget;
         wave += threads_) {
      const std::size_t end = std::min(candidates.size(), wave + threads_);
      std::vector<std::thread> workers;
      for (std::size_t c = wave + 1; c < end; ++c) workers.emplace_back(evaluate, c);
      evaluate(wave);
      for (std::thread& w : workers) w.join();
      for (std::size_t c = wave; c < end; ++c) {  // the lowest index decides, as one thread would
        stats_.oracle_calls += results[c].planner_calls;
        if (results[c].outcome == TreeOutcome::kOutOfBudget) {
          out_of_budget = true;
          break;
        }
        if (results[c].outcome == TreeOutcome::kSuccess) {
          chosen = c;
          break;
        }
      }
    }
    if (out_of_budget && !chosen) {
      ++stats_.fallbacks;
      pool_ = std::move(pool);
      return oracle ? std::optional(placement(*oracle)) : std::nullopt;
    }
    // No candidate's tree packs every order: the one whose tree packs the most (ties: the
    // candidates' order, most plans first), so the set fails for as few orders as it can.
    std::size_t pick = 0;
    if (chosen) {
      pick = *chosen;
    } else {
      for (std::size_t c = 1; c < candidates.size(); ++c) {
        if (results[c].covered > results[pick].covered) pick = c;
      }
    }
    pool_ = std::move(results[pick].pool);
    return placement(candidates[pick]);
  }

  std::uint64_t Seed(const Bin& bin, int type) const {
    std::uint64_t h = Mix(0xcbf29ce484222325ull, static_cast<std::uint64_t>(type));
    for (const Box& b : bin.state.contents.boxes()) {
      h = Mix(Mix(Mix(h, b.lo.x), b.lo.y), b.lo.z);
    }
    return h;
  }

  // How many units of `order` after `type` the oracle fits, in that order; past the deadline,
  // those fitted so far (the tree then runs out of budget at once: a fallback).
  std::size_t FitAlong(const HeightmapBin& state, int type, const ArrivalOrder& order,
                       std::chrono::steady_clock::time_point deadline) const {
    HeightmapBin bin = state;
    std::size_t fitted = 0;
    ArrivalOrder all{type};
    all.insert(all.end(), order.begin(), order.end());
    for (std::size_t k = 0; k < all.size(); ++k) {
      bool out_of_time = false;
      auto p = oracle_.Place(bin, all[k], deadline, out_of_time);
      if (!p) break;
      PlaceInHeightmapBin(bin, BoxAt(p->at, p->size), oracle_.FilterIndex(all[k]),
                          oracle_.Weight(all[k]));
      if (k > 0) ++fitted;
    }
    return fitted;
  }

  // The oracle's offline order of `order`'s units (Jampack's sort: base area down, height up,
  // pick classes kept), which packs sets the arrival order may not.
  std::optional<Plan> SortedPlan(const HeightmapBin& state, const ArrivalOrder& order,
                                 std::chrono::steady_clock::time_point deadline) const {
    ArrivalOrder sorted = order;
    std::stable_sort(sorted.begin(), sorted.end(), [&](int a, int b) {
      const Dims& da = items_[a].size;
      const Dims& db = items_[b].size;
      if (BaseArea(da) != BaseArea(db)) return BaseArea(da) > BaseArea(db);
      return da[2] < db[2];
    });
    if (std::any_of(sorted.begin(), sorted.end(), [&](int t) { return pick_class_[t] > 0; })) {
      std::stable_sort(sorted.begin(), sorted.end(),
                       [&](int a, int b) { return pick_class_[a] < pick_class_[b]; });
    }
    ++stats_.oracle_calls;
    bool out_of_time = false;
    return OfflinePack(oracle_, state, {}, sorted, deadline, out_of_time);
  }

  const StabilityContext& context_;
  const std::vector<ItemType>& items_;
  QuasiOnlineParams params_;
  std::size_t threads_;
  Length resolution_;
  QuasiOnlineOracle oracle_;
  std::vector<int> pick_class_;
  mutable std::vector<Plan> pool_;  // the memo across decisions: plans compatible with the bin
  mutable QuasiOnlineStats stats_;
};

}  // namespace

std::unique_ptr<QuasiOnlinePlanner> MakeQuasiOnline(const StabilityContext& stability,
                                                    const Params& params) {
  return std::make_unique<QuasiOnline>(stability, params);
}

}  // namespace jp
