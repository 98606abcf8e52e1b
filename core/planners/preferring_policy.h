// A first-fit policy (core/planners/first_fit.h) that tries a chosen orientation of each item
// type first: the improvement searches' orientation gene (Jampack's order search, max_volume).
#pragma once

#include <algorithm>
#include <optional>
#include <vector>

#include "core/model/instance.h"
#include "core/planners/planner.h"

namespace jp {

template <class Base>
class PreferringPolicy {
 public:
  using Bin = typename Base::Bin;
  // orientation_first[item]: an index into AllowedOrientations(item), moved to the front of its
  // list (the others keep their order); 0 or out of range keeps the given order.
  PreferringPolicy(const Base& base, const Instance& instance,
                   const std::vector<int>& orientation_first)
      : base_(base), preferred_(instance.items().size()) {
    for (std::size_t i = 0; i < preferred_.size() && i < orientation_first.size(); ++i) {
      std::vector<Dims> list = AllowedOrientations(instance.items()[i]);
      const int k = orientation_first[i];
      if (k <= 0 || k >= static_cast<int>(list.size())) continue;
      std::rotate(list.begin(), list.begin() + k, list.begin() + k + 1);
      preferred_[i] = std::move(list);
    }
  }
  Bin NewBin() const { return base_.NewBin(); }
  bool MayFit(const Bin& bin, Volume volume, const Dims& sorted) const {
    return base_.MayFit(bin, volume, sorted);
  }
  std::optional<PlacementCandidate> FirstFit(const Bin& bin, const std::vector<Dims>& orientations,
                                             int item, double weight, int bin_index) const {
    const std::vector<Dims>& list = preferred_[item].empty() ? orientations : preferred_[item];
    return base_.FirstFit(bin, list, item, weight, bin_index);
  }
  bool Filters() const { return base_.Filters(); }
  void Place(Bin& bin, const Box& placed, int item, double weight) const {
    base_.Place(bin, placed, item, weight);
  }
  void Prune(Bin& bin, Length min_edge, Volume min_volume) const {
    base_.Prune(bin, min_edge, min_volume);
  }
  bool Spent(const Bin& bin, Volume min_volume) const { return base_.Spent(bin, min_volume); }

 private:
  const Base& base_;
  std::vector<std::vector<Dims>> preferred_;  // empty: the given order
};

}  // namespace jp
