#include "core/planners/jampack/jampack_search.h"

#include <algorithm>
#include <functional>
#include <random>

namespace jp {

namespace {

using Less = std::function<bool(const Dims&, const Dims&)>;

// Lexicographic: fewer bins, then more uneven fill (larger sum of squared bin fill fractions, as
// in 1D bin packing search): full bins plus a nearly empty one are close to one bin fewer.
struct Fitness {
  std::size_t bins;
  double unevenness;
  bool operator<=(const Fitness& o) const { return bins < o.bins || (bins == o.bins && unevenness >= o.unevenness); }
  bool operator<(const Fitness& o) const { return bins < o.bins || (bins == o.bins && unevenness > o.unevenness); }
};

Fitness Evaluate(const std::vector<PackedBin>& bins, const Dims& bin_size) {
  const double capacity = static_cast<double>(VolumeOf(bin_size));
  double sum = 0;
  for (const PackedBin& b : bins) {
    Volume v = 0;
    for (const Placement& p : b.placements) v += VolumeOf(p.size);
    const double fill = static_cast<double>(v) / capacity;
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
  for (std::size_t i = 0; i < instance.items().size(); ++i) bin_of[i].assign(instance.items()[i].quantity, -1);
  for (std::size_t b = 0; b < bins.size(); ++b) {
    for (const Placement& p : bins[b].placements) bin_of[p.item][p.unit] = static_cast<int>(b);
  }
  std::vector<int> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = bin_of[order[k].item][order[k].unit];
  return out;
}

}  // namespace

Result<std::vector<PackedBin>> SearchJampackOrders(const Instance& instance, std::vector<Unit> first,
                                                   std::vector<PackedBin> best, int orders,
                                                   std::uint64_t seed, RunControl& control) {
  const std::int64_t total = static_cast<std::int64_t>(first.size());
  Volume volume = 0;
  for (const Unit& u : first) volume += VolumeOf(instance.items()[u.item].size);
  const std::size_t lower_bound = static_cast<std::size_t>((volume + VolumeOf(instance.bin().size) - 1) /
                                                           VolumeOf(instance.bin().size));
  Fitness best_fit = Evaluate(best, instance.bin().size);
  std::vector<Unit> current = first;
  Fitness current_fit = best_fit;
  std::vector<PackedBin> current_bins = best;
  int tried = 0;

  // Returns false when the search must stop (lower bound reached, out of orders or time).
  auto consider = [&](std::vector<Unit> order, bool restart) -> Result<bool> {
    if (best.size() <= lower_bound || tried >= orders) return false;
    ++tried;
    Result<std::vector<PackedBin>> bins = JampackPass(instance, order, nullptr);
    if (!bins.ok()) return bins.status();
    Fitness fit = Evaluate(*bins, instance.bin().size);
    if (fit < best_fit) {
      best_fit = fit;
      best = *bins;
    }
    if (restart || fit <= current_fit) {  // equal moves let the search cross plateaus
      current = std::move(order);
      current_fit = fit;
      current_bins = std::move(bins).value();
    }
    Status s = control.Poll(total);
    if (s.code() == StatusCode::kDeadlineExceeded) return false;  // keep the best plan so far
    if (!s.ok()) return s;
    return true;
  };

  for (const Less& less : Portfolio(instance.bin().size)) {
    std::vector<Unit> order = first;
    std::stable_sort(order.begin(), order.end(), [&](const Unit& a, const Unit& b) {
      return less(instance.items()[a.item].size, instance.items()[b.item].size);
    });
    Result<bool> go = consider(std::move(order), false);
    if (!go.ok()) return go.status();
    if (!*go) return best;
  }

  std::mt19937_64 rng(seed);
  for (;;) {
    std::vector<Unit> order = current;
    const std::vector<int> bin_of = BinOfPosition(order, current_bins, instance);
    const int move = static_cast<int>(rng() % 3);
    if (move == 0) {
      // Units of the emptiest bin first: they are the ones a better plan must fit elsewhere.
      std::size_t weakest = 0;
      Volume least = -1;
      for (std::size_t b = 0; b < current_bins.size(); ++b) {
        Volume v = 0;
        for (const Placement& p : current_bins[b].placements) v += VolumeOf(p.size);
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
    Result<bool> go = consider(std::move(order), false);
    if (!go.ok()) return go.status();
    if (!*go) return best;
  }
}

}  // namespace jp
