#include "core/planners/online.h"

#include <algorithm>

#include "core/planners/ep_ffd/ep_ffd_policy.h"
#include "core/planners/jampack/jampack_policy.h"

namespace jp {

namespace {

// First fit over the open bins with a skeleton policy (core/planners/first_fit.h). Without the
// remaining units it cannot prune free space; that changes no placement, only speed.
template <class Policy>
class OnlineFirstFit final : public OnlinePlanner {
 public:
  explicit OnlineFirstFit(Policy policy) : policy_(std::move(policy)) {}

  int OpenBin() override {
    bins_.push_back({policy_.NewBin(), true});
    return static_cast<int>(bins_.size()) - 1;
  }

  std::optional<OnlinePlacement> Propose(const ItemType& item, std::span<const ItemType>,
                                         std::span<const ItemType>) const override {
    const std::vector<Dims> orientations = AllowedOrientations(item.size, item.rotation);
    Dims sorted = item.size;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      if (!bins_[b].open || !policy_.MayFit(bins_[b].state, VolumeOf(item.size), sorted)) continue;
      if (auto fit = policy_.FirstFit(bins_[b].state, orientations, item.weight)) {
        return OnlinePlacement{static_cast<int>(b), fit->at, fit->size, fit->support};
      }
    }
    return std::nullopt;
  }

  void Commit(const ItemType& item, const OnlinePlacement& p) override {
    policy_.Place(bins_.at(p.bin).state, BoxAt(p.at, p.size), item.weight);
  }

  void CloseBin(int bin) override { bins_.at(bin).open = false; }

  std::vector<int> OpenBins() const override {
    std::vector<int> out;
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      if (bins_[b].open) out.push_back(static_cast<int>(b));
    }
    return out;
  }
  const BinContents& Contents(int bin) const override { return bins_.at(bin).state.contents; }
  const FreeSpace* Space(int bin) const override {
    if constexpr (requires(const typename Policy::Bin& b) { b.space; }) {
      return &bins_.at(bin).state.space;
    } else {
      (void)bin;
      return nullptr;
    }
  }

 private:
  struct Bin {
    typename Policy::Bin state;
    bool open;
  };
  Policy policy_;
  std::vector<Bin> bins_;
};

}  // namespace

std::unique_ptr<OnlinePlanner> MakeJampackOnline(const BinType& bin,
                                                 const PackingOptions& options) {
  return std::make_unique<OnlineFirstFit<JampackPolicy>>(JampackPolicy(bin, options.min_support));
}

std::unique_ptr<OnlinePlanner> MakeEpFfdOnline(const BinType& bin, const PackingOptions& options) {
  return std::make_unique<OnlineFirstFit<EpFfdPolicy>>(EpFfdPolicy(bin, options.min_support));
}

}  // namespace jp
