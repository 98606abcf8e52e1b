// What every item-at-a-time planner keeps alike: its bins (a planner's own state per bin, open
// or closed) and the item index the stability filter reads. Internal to core/planners.
#pragma once

#include <vector>

#include "core/planners/online.h"
#include "core/stability/stability_model.h"

namespace jp {

// BinState must have `contents` (the bin's BinContents); Base is OnlinePlanner or an interface
// derived from it.
template <class BinState, class Base = OnlinePlanner>
class OnlineBins : public Base {
 public:
  void CloseBin(int bin) override { bins_.at(bin).open = false; }
  std::vector<int> OpenBins() const override {
    std::vector<int> out;
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      if (bins_[b].open) out.push_back(static_cast<int>(b));
    }
    return out;
  }
  const BinContents& Contents(int bin) const override { return bins_.at(bin).state.contents; }

 protected:
  explicit OnlineBins(const StabilityContext* stability) : stability_(stability) {}
  int Open(BinState state) {
    bins_.push_back({std::move(state), true});
    return static_cast<int>(bins_.size()) - 1;
  }
  int IndexOf(const ItemType& item) const { return stability_ ? stability_->ItemIndex(item) : 0; }

  struct Bin {
    BinState state;
    bool open;
  };
  const StabilityContext* stability_;
  std::vector<Bin> bins_;
};

}  // namespace jp
