#include "core/planners/max_volume/max_volume.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>

#include "core/parallel.h"
#include "core/planners/ep_ffd/ep_ffd_policy.h"
#include "core/planners/first_fit.h"
#include "core/planners/jampack/jampack_policy.h"
#include "core/run_control.h"

namespace jp {

namespace {

// A first-fit policy restricted to one bin: the first bin that takes a unit is the only one;
// every later bin is dead (takes nothing), so FirstFitPass leaves the units the one bin cannot
// take out (Filters() is true) instead of opening bins for them. Each item's orientations are
// tried with its chosen one first.
template <class Policy>
class OneBinPolicy {
 public:
  struct Bin {
    std::optional<typename Policy::Bin> state;  // empty: a dead bin
  };

  OneBinPolicy(const Policy& inner, const std::vector<int>& first_orientation)
      : inner_(inner), first_orientation_(first_orientation) {}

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
    std::vector<Dims> ordered = orientations;
    const std::size_t first = static_cast<std::size_t>(first_orientation_[item]) % ordered.size();
    std::rotate(ordered.begin(), ordered.begin() + static_cast<std::ptrdiff_t>(first),
                ordered.begin() + static_cast<std::ptrdiff_t>(first) + 1);
    return inner_.FirstFit(*bin.state, ordered, item, weight, bin_index);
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
  const std::vector<int>& first_orientation_;
  mutable bool loaded_ = false;  // one pass per policy object: set once the one bin has a unit
};

// A chromosome: item-type order keys, then one orientation key per item type, all in [0, 1).
using Keys = std::vector<double>;

double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

class Decoder {
 public:
  Decoder(const Instance& instance, const std::vector<Unit>& units,
          const StabilityContext& stability, const Params& params)
      : instance_(instance), stability_(stability), params_(params) {
    by_item_.resize(instance.items().size());
    for (const Unit& u : units) by_item_[u.item].push_back(u);
    for (int i = 0; i < static_cast<int>(by_item_.size()); ++i) {
      if (!by_item_[i].empty()) types_.push_back(i);
    }
  }
  int genes() const { return 2 * static_cast<int>(types_.size()); }
  const std::vector<int>& types() const { return types_; }

  // The single-bin pass for `keys`: a plan of one bin.
  Result<std::vector<PackedBin>> Decode(const Keys& keys) const {
    const int t = static_cast<int>(types_.size());
    std::vector<int> rank(t);
    std::iota(rank.begin(), rank.end(), 0);
    std::stable_sort(rank.begin(), rank.end(), [&](int a, int b) { return keys[a] < keys[b]; });
    std::vector<Unit> order;
    std::vector<int> first_orientation(instance_.items().size(), 0);
    for (int r : rank) {
      const int item = types_[r];
      order.insert(order.end(), by_item_[item].begin(), by_item_[item].end());
      // 6 slots; FirstFit takes them modulo the item's count of distinct orientations.
      first_orientation[item] = std::min(5, static_cast<int>(keys[t + r] * 6));
    }
    KeepPickClassOrder(instance_, order);
    const PackingOptions& o = instance_.options();
    const PlacementPredicate* accept = &params_.accept_placement;
    Result<std::vector<PackedBin>> bins = [&]() -> Result<std::vector<PackedBin>> {
      if (params_.planner == Planner::kEpFfd) {
        const EpFfdPolicy inner(instance_.bin(), o.min_support, &stability_, o.buffer, accept);
        return FirstFitPass(instance_, order, OneBinPolicy(inner, first_orientation), nullptr);
      }
      const JampackPolicy inner(instance_.bin(), o.min_support, &stability_, o.buffer, accept);
      return FirstFitPass(instance_, order, OneBinPolicy(inner, first_orientation), nullptr);
    }();
    if (bins.ok() && bins->empty()) bins->emplace_back();
    return bins;
  }

  // The keys that decode to the planner's own sort (Jampack: base area then height; EP-FFD:
  // volume then height), each type in its given orientation first.
  Keys SortedKeys() const {
    const int t = static_cast<int>(types_.size());
    std::vector<Unit> heads;
    for (int item : types_) heads.push_back(by_item_[item].front());
    if (params_.planner == Planner::kEpFfd) {
      std::stable_sort(heads.begin(), heads.end(), [&](const Unit& a, const Unit& b) {
        const Dims& x = instance_.items()[a.item].size;
        const Dims& y = instance_.items()[b.item].size;
        return VolumeOf(x) != VolumeOf(y) ? VolumeOf(x) > VolumeOf(y) : x[2] > y[2];
      });
    } else {
      SortByBaseAreaThenHeight(instance_, heads);
    }
    Keys keys(2 * t, 0.0);
    for (int k = 0; k < t; ++k) {
      const int r = static_cast<int>(std::find(types_.begin(), types_.end(), heads[k].item) -
                                     types_.begin());
      keys[r] = (k + 0.5) / t;
    }
    return keys;
  }

 private:
  const Instance& instance_;
  const StabilityContext& stability_;
  const Params& params_;
  std::vector<std::vector<Unit>> by_item_;
  std::vector<int> types_;  // items with units to load, in item order
};

Volume Loaded(const std::vector<PackedBin>& bins) {
  return bins.empty() ? 0 : PackedVolume(bins.front());
}

}  // namespace

Result<std::vector<PackedBin>> PackMaxVolume(const Instance& instance,
                                             const std::vector<Unit>& units,
                                             const StabilityContext& stability,
                                             RunControl& control, const Params& params,
                                             const MaxVolumeSearch& search) {
  const Decoder decoder(instance, units, stability, params);
  control.CountCandidate();
  Result<std::vector<PackedBin>> first = decoder.Decode(decoder.SortedKeys());
  if (!first.ok()) return first;
  std::vector<PackedBin> best = std::move(first).value();
  Volume best_volume = Loaded(best);
  control.Offer(best);
  Volume all_units = 0;
  for (const Unit& u : units) all_units += VolumeOf(instance.items()[u.item].size);
  // Nothing left to gain: every unit loaded, the bin full, the order kept, or nothing to order.
  const Volume bound = std::min(all_units, VolumeOf(instance.bin().size));
  if (best_volume >= bound || !instance.options().sort_items || decoder.genes() == 0) return best;

  const std::int64_t total = static_cast<std::int64_t>(units.size());
  const std::int64_t budget =
      params.max_candidates > 0 ? params.max_candidates : kMaxVolumeDefaultCandidates;
  std::int64_t spent = 1;
  std::mt19937_64 rng(params.jampack.seed);
  const int p = std::max(4, search.population);
  const int elite = std::max(1, static_cast<int>(search.elite * p));
  const int mutants = std::max(1, static_cast<int>(search.mutants * p));
  const int genes = decoder.genes();
  auto random_keys = [&] {
    Keys k(genes);
    for (double& g : k) g = Uniform(rng);
    return k;
  };
  struct Member {
    Keys keys;
    Volume volume = -1;  // -1: not decoded yet
  };
  std::vector<Member> population;
  population.push_back({decoder.SortedKeys(), best_volume});
  while (static_cast<int>(population.size()) < p) population.push_back({random_keys(), -1});

  ThreadTeam team(control.threads());
  for (;;) {
    // Decode the new members in parallel; which ones and their keys never depend on threads.
    std::vector<int> fresh;
    for (int k = 0; k < p; ++k) {
      if (population[k].volume >= 0) continue;
      if (spent >= budget || !control.TakeCandidate()) break;
      ++spent;
      fresh.push_back(k);
    }
    std::vector<std::optional<Result<std::vector<PackedBin>>>> decoded(fresh.size());
    team.Run(static_cast<int>(fresh.size()),
             [&](int k) { decoded[k] = decoder.Decode(population[fresh[k]].keys); });
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      if (!decoded[k]->ok()) return decoded[k]->status();
      Member& m = population[fresh[k]];
      m.volume = Loaded(**decoded[k]);
      if (m.volume > best_volume) {
        best_volume = m.volume;
        best = std::move(*decoded[k]).value();
        control.Offer(best);
      }
    }
    const bool out_of_work = std::any_of(population.begin(), population.end(),
                                         [](const Member& m) { return m.volume < 0; });
    if (out_of_work || best_volume >= bound) return best;
    Status s = control.Poll(total);
    if (s.code() == StatusCode::kDeadlineExceeded) return best;  // the best plan so far
    if (!s.ok()) return s;

    // The next generation: the elite, fresh mutants, and children of an elite and a non-elite
    // parent that take each key from the elite one with probability elite_bias.
    std::stable_sort(population.begin(), population.end(),
                     [](const Member& a, const Member& b) { return a.volume > b.volume; });
    std::vector<Member> next(population.begin(), population.begin() + elite);
    for (int k = 0; k < mutants; ++k) next.push_back({random_keys(), -1});
    while (static_cast<int>(next.size()) < p) {
      const Member& a = population[rng() % elite];
      const Member& b = population[elite + rng() % (p - elite)];
      Keys child(genes);
      for (int g = 0; g < genes; ++g) {
        child[g] = Uniform(rng) < search.elite_bias ? a.keys[g] : b.keys[g];
      }
      next.push_back({std::move(child), -1});
    }
    population = std::move(next);
  }
}

}  // namespace jp
