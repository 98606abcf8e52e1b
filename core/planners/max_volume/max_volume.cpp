#include "core/planners/max_volume/max_volume.h"

#include <algorithm>
#include <mutex>
#include <optional>

#include "core/parallel.h"
#include "core/planners/ep_ffd/ep_ffd_policy.h"
#include "core/planners/first_fit.h"
#include "core/planners/jampack/jampack_policy.h"
#include "core/planners/preferring_policy.h"
#include "core/run_control.h"
#include "core/search/brkga.h"

namespace jp {

namespace {

// A first-fit policy restricted to one bin: the first bin that takes a unit is the only one;
// every later bin is dead (takes nothing), so FirstFitPass leaves the units the one bin cannot
// take out (Filters() is true) instead of opening bins for them.
template <class Policy>
class OneBinPolicy {
 public:
  struct Bin {
    std::optional<typename Policy::Bin> state;  // empty: a dead bin
  };

  explicit OneBinPolicy(const Policy& inner) : inner_(inner) {}

  Bin NewBin() const {
    if (loaded_) return {};
    return {inner_.NewBin()};
  }
  bool MayFit(const Bin& bin, Volume volume, const Dims& sorted) const {
    return bin.state && inner_.MayFit(*bin.state, volume, sorted);
  }
  std::optional<PlacementCandidate> FirstFit(const Bin& bin, const std::vector<Dims>& orientations,
                                             int item, double weight, int bin_index) const {
    if (!bin.state) return std::nullopt;
    return inner_.FirstFit(*bin.state, orientations, item, weight, bin_index);
  }
  bool Filters() const { return true; }
  void Place(Bin& bin, const Box& placed, int item, double weight) const {
    inner_.Place(*bin.state, placed, item, weight);
    loaded_ = true;
  }
  void Prune(Bin& bin, Length min_edge, Volume min_volume) const {
    if (bin.state) inner_.Prune(*bin.state, min_edge, min_volume);
  }
  bool Spent(const Bin& bin, Volume min_volume) const {
    return !bin.state || inner_.Spent(*bin.state, min_volume);
  }

 private:
  const Policy& inner_;
  mutable bool loaded_ = false;  // one pass per policy object: set once the one bin has a unit
};

// A chromosome (search::RandomKeys): a key per unit (the units are loaded by ascending key),
// then a key per box type choosing the orientation its units try first.
class Decoder {
 public:
  Decoder(const Instance& instance, const std::vector<Unit>& units,
          const StabilityContext& stability, const Params& params)
      : instance_(instance), units_(units), stability_(stability), params_(params) {
    for (const ItemType& item : instance.items()) {
      orientations_.push_back(static_cast<int>(AllowedOrientations(item).size()));
    }
  }
  int genes() const { return static_cast<int>(units_.size() + instance_.items().size()); }

  // The single-bin pass for `keys`: a plan of one bin.
  Result<std::vector<PackedBin>> Decode(const search::RandomKeys& keys) const {
    const int n = static_cast<int>(units_.size());
    std::vector<Unit> order;
    order.reserve(units_.size());
    for (int index : search::OrderOfKeys(keys, n)) order.push_back(units_[index]);
    KeepPickClassOrder(instance_, order);
    std::vector<int> first_orientation(instance_.items().size(), 0);
    for (std::size_t i = 0; i < first_orientation.size(); ++i) {
      // 6 slots, taken modulo the item's count of distinct orientations.
      first_orientation[i] = std::min(5, static_cast<int>(keys[n + i] * 6)) % orientations_[i];
    }
    const PackingOptions& o = instance_.options();
    const PlacementPredicate* accept = &params_.accept_placement;
    Result<std::vector<PackedBin>> bins = [&]() -> Result<std::vector<PackedBin>> {
      if (params_.planner == Planner::kEpFfd) {
        const EpFfdPolicy inner(instance_.bin(), o.min_support, &stability_, o.buffer, accept);
        const PreferringPolicy<EpFfdPolicy> preferring(inner, instance_, first_orientation);
        return FirstFitPass(instance_, order, OneBinPolicy(preferring), nullptr);
      }
      const JampackPolicy inner(instance_.bin(), o.min_support, &stability_, o.buffer, accept);
      const PreferringPolicy<JampackPolicy> preferring(inner, instance_, first_orientation);
      return FirstFitPass(instance_, order, OneBinPolicy(preferring), nullptr);
    }();
    if (bins.ok() && bins->empty()) bins->emplace_back();
    return bins;
  }

  // Keys for the units in `order` (a permutation of the units), each type its given
  // orientation first.
  search::RandomKeys KeysOf(const std::vector<Unit>& order) const {
    std::vector<std::vector<int>> index_of(instance_.items().size());
    for (int k = 0; k < static_cast<int>(units_.size()); ++k) {
      index_of[units_[k].item].push_back(k);
    }
    std::vector<int> position_of(units_.size());
    std::vector<std::size_t> next(instance_.items().size(), 0);
    for (int p = 0; p < static_cast<int>(order.size()); ++p) {
      position_of[index_of[order[p].item][next[order[p].item]++]] = p;
    }
    return search::KeysOfOrder(position_of, genes());
  }

  // Jampack's sort (base area, then height), then by volume (EP-FFD's) and by height, each
  // type's units together; the first is the first pass.
  std::vector<search::RandomKeys> Seeds() const {
    std::vector<search::RandomKeys> out;
    std::vector<Unit> order = units_;
    SortByBaseAreaThenHeight(instance_, order);
    out.push_back(KeysOf(order));
    const auto& items = instance_.items();
    for (auto key : {+[](const Dims& d) { return static_cast<double>(VolumeOf(d)); },
                     +[](const Dims& d) { return static_cast<double>(d[2]); }}) {
      order = units_;
      std::stable_sort(order.begin(), order.end(), [&](const Unit& a, const Unit& b) {
        return key(items[a.item].size) > key(items[b.item].size);
      });
      out.push_back(KeysOf(order));
    }
    return out;
  }

 private:
  const Instance& instance_;
  const std::vector<Unit>& units_;
  const StabilityContext& stability_;
  const Params& params_;
  std::vector<int> orientations_;  // per item type: how many distinct orientations it has
};

Volume Loaded(const std::vector<PackedBin>& bins) {
  return bins.empty() ? 0 : PackedVolume(bins.front());
}

}  // namespace

Result<std::vector<PackedBin>> PackMaxVolume(const Instance& instance,
                                             const std::vector<Unit>& units,
                                             const StabilityContext& stability, RunControl& control,
                                             const Params& params) {
  const Decoder decoder(instance, units, stability, params);
  const std::vector<search::RandomKeys> seeds = decoder.Seeds();
  control.CountCandidate();
  Result<std::vector<PackedBin>> first = decoder.Decode(seeds.front());
  if (!first.ok()) return first;
  std::vector<PackedBin> best = std::move(first).value();
  Volume best_volume = Loaded(best);
  control.Offer(best);
  Volume all_units = 0;
  for (const Unit& u : units) all_units += VolumeOf(instance.items()[u.item].size);
  // Nothing left to gain: every unit loaded, the bin full, or the order kept.
  const Volume bound = std::min(all_units, VolumeOf(instance.bin().size));
  if (best_volume >= bound || !instance.options().sort_items || units.empty()) return best;

  const std::int64_t total = static_cast<std::int64_t>(units.size());
  const std::int64_t budget =
      params.max_candidates > 0 ? params.max_candidates : kMaxVolumeDefaultCandidates;
  std::int64_t taken = 1;
  std::mutex failure_mutex;
  Status failure = Status::Ok(), stopped = Status::Ok();
  search::Brkga<std::vector<PackedBin>> ga(
      decoder.genes(), {.population = kMaxVolumePopulation, .seed = params.jampack.seed},
      [&](const search::RandomKeys& keys) {
        Result<std::vector<PackedBin>> bins = decoder.Decode(keys);
        if (!bins.ok()) {
          const std::lock_guard<std::mutex> lock(failure_mutex);
          if (failure.ok()) failure = bins.status();
          return search::Decoded<std::vector<PackedBin>>{};
        }
        // Lower is better: the loaded volume, negated (exact in a double below 2^53).
        const double fitness = -static_cast<double>(Loaded(*bins));
        return search::Decoded<std::vector<PackedBin>>{fitness, std::move(bins).value()};
      });
  ThreadTeam team(control.threads());
  ga.Run(
      seeds, team, control.threads(),
      [&] {
        if (taken >= budget || best_volume >= bound) return false;
        {
          const std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure.ok()) return false;
        }
        if (!control.TakeCandidate()) return false;
        Status s = control.Poll(total);
        if (!s.ok()) {
          if (s.code() != StatusCode::kDeadlineExceeded) stopped = s;  // out of time: the best
          return false;
        }
        ++taken;
        return true;
      },
      [&](const search::BrkgaBest<std::vector<PackedBin>>& found) {
        if (!found.plan || Loaded(*found.plan) <= best_volume) return;
        best = *found.plan;
        best_volume = Loaded(best);
        control.Offer(best);
      });
  if (!stopped.ok()) return stopped;
  if (!failure.ok()) return failure;
  return best;
}

}  // namespace jp
