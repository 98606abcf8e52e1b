#include "core/planners/online.h"

#include <algorithm>

#include "core/planners/ep_ffd/ep_ffd_policy.h"
#include "core/planners/jampack/jampack_policy.h"
#include "core/planners/online_bins.h"

namespace jp {

namespace {

// First fit over the open bins with a skeleton policy (core/planners/first_fit.h). Without the
// remaining units it cannot prune free space; that changes no placement, only speed.
template <class Policy>
class OnlineFirstFit final : public OnlineBins<typename Policy::Bin> {
  using Base = OnlineBins<typename Policy::Bin>;
  using Base::bins_;
  using Base::IndexOf;

 public:
  OnlineFirstFit(Policy policy, const StabilityContext* stability)
      : Base(stability), policy_(std::move(policy)) {}

  int OpenBin() override { return this->Open(policy_.NewBin()); }

  std::optional<OnlinePlacement> Propose(const ItemType& item, std::span<const ItemType>,
                                         std::span<const ItemType>) const override {
    const int index = IndexOf(item);
    if (index < 0) return std::nullopt;
    const std::vector<Dims> orientations = AllowedOrientations(item);
    Dims sorted = item.size;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      if (!bins_[b].open || !policy_.MayFit(bins_[b].state, VolumeOf(item.size), sorted)) continue;
      if (auto fit = policy_.FirstFit(bins_[b].state, orientations, index, item.weight)) {
        return OnlinePlacement{static_cast<int>(b), fit->at, fit->size, fit->support};
      }
    }
    return std::nullopt;
  }

  void Commit(const ItemType& item, const OnlinePlacement& p) override {
    policy_.Place(bins_.at(p.bin).state, BoxAt(p.at, p.size), IndexOf(item), item.weight);
  }

  const FreeSpace* Space(int bin) const override {
    if constexpr (requires(const typename Policy::Bin& b) { b.space; }) {
      return &bins_.at(bin).state.space;
    } else {
      (void)bin;
      return nullptr;
    }
  }

 private:
  Policy policy_;
};

}  // namespace

std::unique_ptr<OnlinePlanner> MakeJampackOnline(const BinType& bin,
                                                 const PackingOptions& options) {
  return std::make_unique<OnlineFirstFit<JampackPolicy>>(JampackPolicy(bin, options.min_support),
                                                         nullptr);
}

std::unique_ptr<OnlinePlanner> MakeJampackOnline(const StabilityContext& stability) {
  const Instance& in = stability.instance();
  return std::make_unique<OnlineFirstFit<JampackPolicy>>(
      JampackPolicy(in.bin(), in.options().min_support, &stability, in.options().buffer),
      &stability);
}

std::unique_ptr<OnlinePlanner> MakeEpFfdOnline(const StabilityContext& stability) {
  const Instance& in = stability.instance();
  return std::make_unique<OnlineFirstFit<EpFfdPolicy>>(
      EpFfdPolicy(in.bin(), in.options().min_support, &stability, in.options().buffer), &stability);
}

std::unique_ptr<OnlinePlanner> MakeEpFfdOnline(const BinType& bin, const PackingOptions& options) {
  return std::make_unique<OnlineFirstFit<EpFfdPolicy>>(EpFfdPolicy(bin, options.min_support),
                                                       nullptr);
}

}  // namespace jp
