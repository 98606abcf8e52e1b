#include "core/planners/jampack/jampack_search.h"

#include <algorithm>
#include <functional>
#include <optional>
#include <random>

#include "core/parallel.h"
#include "core/stability/stability_model.h"

namespace jp {

namespace {

using Less = std::function<bool(const Dims&, const Dims&)>;

// Lexicographic: fewer bins, then more uneven fill (larger sum of squared bin fill fractions, as
// in 1D bin packing search): full bins plus a nearly empty one are close to one bin fewer.
struct Fitness {
  std::size_t bins;
  double unevenness;
  bool operator<=(const Fitness& o) const {
    return bins < o.bins || (bins == o.bins && unevenness >= o.unevenness);
  }
  bool operator<(const Fitness& o) const {
    return bins < o.bins || (bins == o.bins && unevenness > o.unevenness);
  }
};

Fitness Evaluate(const std::vector<PackedBin>& bins, const Dims& bin_size) {
  const double capacity = static_cast<double>(VolumeOf(bin_size));
  double sum = 0;
  for (const PackedBin& b : bins) {
    const double fill = static_cast<double>(PackedVolume(b)) / capacity;
    sum += fill * fill;
  }
  return {bins.size(), sum};
}

// Sort orders of Crainic et al. (2008) besides the paper's base-area/height order.
std::vector<Less> Portfolio(const Dims& bin) {
  const Area area_step = std::max<Area>(1, BaseArea(bin) / 10);
  const Length height_step = std::max<Length>(1, bin[2] / 10);
  return {
      [](const Dims& a, const Dims& b) {  // volume, then height
        if (VolumeOf(a) != VolumeOf(b)) return VolumeOf(a) > VolumeOf(b);
        return a[2] > b[2];
      },
      [area_step](const Dims& a, const Dims& b) {  // clustered area-height
        if (BaseArea(a) / area_step != BaseArea(b) / area_step) return BaseArea(a) > BaseArea(b);
        return a[2] > b[2];
      },
      [height_step](const Dims& a, const Dims& b) {  // clustered height-area
        if (a[2] / height_step != b[2] / height_step) return a[2] > b[2];
        return BaseArea(a) > BaseArea(b);
      },
      [](const Dims& a, const Dims& b) {  // longest edge, then volume
        Length ma = std::max({a[0], a[1], a[2]}), mb = std::max({b[0], b[1], b[2]});
        if (ma != mb) return ma > mb;
        return VolumeOf(a) > VolumeOf(b);
      },
  };
}

// Which bin each position of `order` ended up in.
std::vector<int> BinOfPosition(const std::vector<Unit>& order, const std::vector<PackedBin>& bins,
                               const Instance& instance) {
  std::vector<std::vector<int>> bin_of(instance.items().size());
  for (std::size_t i = 0; i < instance.items().size(); ++i)
    bin_of[i].assign(instance.items()[i].quantity, -1);
  for (std::size_t b = 0; b < bins.size(); ++b) {
    for (const Placement& p : bins[b].placements) bin_of[p.item][p.unit] = static_cast<int>(b);
  }
  std::vector<int> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = bin_of[order[k].item][order[k].unit];
  return out;
}

// The next order the search tries from `current` (whose plan is `current_bins`).
std::vector<Unit> Perturb(const std::vector<Unit>& current,
                          const std::vector<PackedBin>& current_bins, const Instance& instance,
                          std::mt19937_64& rng) {
  std::vector<Unit> order = current;
  const std::vector<int> bin_of = BinOfPosition(order, current_bins, instance);
  const int move = static_cast<int>(rng() % 3);
  if (move == 0) {
    // Units of the emptiest bin first: they are the ones a better plan must fit elsewhere.
    std::size_t weakest = 0;
    Volume least = -1;
    for (std::size_t b = 0; b < current_bins.size(); ++b) {
      const Volume v = PackedVolume(current_bins[b]);
      if (least < 0 || v < least) least = v, weakest = b;
    }
    std::stable_partition(order.begin(), order.end(), [&, k = std::size_t{0}](const Unit&) mutable {
      return bin_of[k++] == static_cast<int>(weakest);
    });
  } else {
    // Swap (or move forward) a unit with one that ended up in another bin.
    std::uniform_int_distribution<std::size_t> pick(0, order.size() - 1);
    std::size_t i = pick(rng), j = pick(rng);
    for (int attempt = 0; attempt < 8 && bin_of[i] == bin_of[j]; ++attempt) j = pick(rng);
    if (i > j) std::swap(i, j);
    if (move == 1) {
      std::swap(order[i], order[j]);
    } else {
      std::rotate(order.begin() + i, order.begin() + j, order.begin() + j + 1);
    }
  }
  KeepPickClassOrder(instance, order);
  return order;
}

// A candidate order and its pass, evaluated ahead of the sequential decision about it.
struct Candidate {
  std::vector<Unit> order;
  std::mt19937_64 rng_after;  // the generator's state once this order was drawn
  std::optional<Result<std::vector<PackedBin>>> bins;
};

void EvaluateBatch(std::vector<Candidate>& batch, const Instance& instance,
                   const StabilityContext& stability, ThreadTeam& team,
                   const PlacementPredicate* accept) {
  team.Run(static_cast<int>(batch.size()), [&](int k) {
    batch[k].bins = JampackPass(instance, batch[k].order, stability, nullptr, accept);
  });
}

}  // namespace

// The search is sequential by definition (each order derives from the current one). With
// several threads it evaluates a batch of orders drawn as if every one before were rejected;
// decisions are still taken in order, and after the first accepted order the rest of the batch
// is dropped and the generator rewound to that order's state. So the plan never depends on the
// number of threads: only the work done in vain does.
Result<std::vector<PackedBin>> SearchJampackOrders(
    const Instance& instance, std::vector<Unit> first, std::vector<PackedBin> best, int orders,
    std::uint64_t seed, const StabilityContext& stability, RunControl& control) {
  const std::int64_t total = static_cast<std::int64_t>(first.size());
  Volume volume = 0;
  for (const Unit& u : first) volume += VolumeOf(instance.items()[u.item].size);
  const std::size_t lower_bound =
      static_cast<std::size_t>(VolumeLowerBound(volume, instance.bin().size));
  const int threads = control.threads();
  const PlacementPredicate* accept = &control.params().accept_placement;
  ThreadTeam team(threads);
  Fitness best_fit = Evaluate(best, instance.bin().size);
  std::vector<Unit> current = first;
  Fitness current_fit = best_fit;
  std::vector<PackedBin> current_bins = best;
  int tried = 0;

  // At kEquilibrium the search screens at StabilityContext::Screening (kCom, or the tipping
  // bound under a lateral load); `result` is the best plan built at the requested
  // level, and `finalists` the best screened orders, decoded at that level when the search ends.
  const bool screening = stability.level() == StabilityLevel::kEquilibrium;
  const StabilityContext pass_level = screening ? stability.Screening() : stability;
  std::vector<PackedBin> result = best;
  const Fitness first_fit = best_fit;
  struct Finalist {
    Fitness fit;
    std::vector<Unit> order;
  };
  std::vector<Finalist> finalists;  // best first, at most kEquilibriumFinalists
  auto keep_finalist = [&](const Fitness& fit, const std::vector<Unit>& order) {
    if (!(fit < first_fit)) return;  // screened no better than the checked first plan
    auto at = std::find_if(finalists.begin(), finalists.end(),
                           [&](const Finalist& f) { return fit < f.fit; });
    if (at - finalists.begin() >= kEquilibriumFinalists) return;
    finalists.insert(at, {fit, order});
    if (static_cast<int>(finalists.size()) > kEquilibriumFinalists) finalists.pop_back();
  };
  // The search is over: the best plan at the requested level.
  auto finish = [&]() -> Result<std::vector<PackedBin>> {
    if (!screening) return best;
    Fitness result_fit = first_fit;
    for (const Finalist& f : finalists) {
      // Out of time: the best checked plan so far (at worst the first) stands.
      Status s = control.Poll(total);
      if (s.code() == StatusCode::kDeadlineExceeded) break;
      if (!s.ok()) return s;
      control.CountCandidate();
      Result<std::vector<PackedBin>> bins =
          JampackPass(instance, f.order, stability, nullptr, accept);
      if (!bins.ok()) return bins.status();
      const Fitness fit = Evaluate(*bins, instance.bin().size);
      if (fit < result_fit) {
        result_fit = fit;
        result = std::move(bins).value();
        control.Offer(result);
      }
    }
    return result;
  };

  // Decides about one evaluated order; returns false when the search must stop (lower bound
  // reached, out of orders, work or time), and sets `accepted` when it became the current one.
  auto consider = [&](Candidate& c, bool& accepted) -> Result<bool> {
    accepted = false;
    if (best.size() <= lower_bound || tried >= orders || !control.TakeCandidate()) return false;
    ++tried;
    Result<std::vector<PackedBin>>& bins = *c.bins;
    if (!bins.ok()) return bins.status();
    Fitness fit = Evaluate(*bins, instance.bin().size);
    if (screening) keep_finalist(fit, c.order);
    if (fit < best_fit) {
      best_fit = fit;
      best = *bins;
      if (!screening) control.Offer(best);
    }
    if (fit <= current_fit) {  // equal moves let the search cross plateaus
      current = std::move(c.order);
      current_fit = fit;
      current_bins = std::move(bins).value();
      accepted = true;
    }
    Status s = control.Poll(total);
    if (s.code() == StatusCode::kDeadlineExceeded) return false;  // keep the best plan so far
    if (!s.ok()) return s;
    return true;
  };
  // How many orders are worth evaluating ahead: no more than may still be tried.
  auto batch_size = [&] { return std::max(1, std::min(threads, orders - tried)); };

  std::vector<Candidate> portfolio;
  for (const Less& less : Portfolio(instance.bin().size)) {
    std::vector<Unit> order = first;
    std::stable_sort(order.begin(), order.end(), [&](const Unit& a, const Unit& b) {
      return less(instance.items()[a.item].size, instance.items()[b.item].size);
    });
    KeepPickClassOrder(instance, order);
    portfolio.push_back({std::move(order), {}, std::nullopt});
  }
  // The portfolio's orders do not depend on each other's outcome.
  for (std::size_t from = 0; from < portfolio.size();) {
    const std::size_t to =
        std::min(portfolio.size(), from + static_cast<std::size_t>(batch_size()));
    std::vector<Candidate> batch(std::make_move_iterator(portfolio.begin() + from),
                                 std::make_move_iterator(portfolio.begin() + to));
    EvaluateBatch(batch, instance, pass_level, team, accept);
    for (Candidate& c : batch) {
      bool accepted;
      Result<bool> go = consider(c, accepted);
      if (!go.ok()) return go.status();
      if (!*go) return finish();
    }
    from = to;
  }

  std::mt19937_64 rng(seed);
  for (;;) {
    std::vector<Candidate> batch;
    const int size = batch_size();
    for (int k = 0; k < size; ++k) {
      std::vector<Unit> order = Perturb(current, current_bins, instance, rng);
      batch.push_back({std::move(order), rng, std::nullopt});
    }
    EvaluateBatch(batch, instance, pass_level, team, accept);
    for (Candidate& c : batch) {
      bool accepted;
      Result<bool> go = consider(c, accepted);
      if (!go.ok()) return go.status();
      if (!*go) return finish();
      rng = c.rng_after;
      if (accepted) break;  // the later orders were drawn from a state that is gone
    }
  }
}

}  // namespace jp
