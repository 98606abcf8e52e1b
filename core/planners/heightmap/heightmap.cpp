// The heightmap-minimization planner (thesis 002, §2-3-4, Algorithms 5 and 6): offline, one bin
// open at a time (1-bounded): a pass over the remaining units places each with its upright
// orientations; the units that found no place are retried after the pass with every allowed
// orientation (Algorithm 6, lines 16-27); those still unplaced open the next bin. Online, the
// same search for one unit in the open bins (the quasi-online policy's oracle).
#include <algorithm>

#include "core/planners/heightmap/search.h"
#include "core/planners/heightmap/shaped.h"
#include "core/planners/heightmap/two_passes.h"
#include "core/planners/online_bins.h"
#include "core/planners/planner.h"
#include "core/run_control.h"

namespace jp {

namespace {

Length ResolutionFor(const Instance& instance, const HeightmapParams& params) {
  if (params.resolution > 0) return params.resolution;
  std::vector<Dims> sizes;
  for (const ItemType& item : instance.items()) sizes.push_back(item.size);
  return AutoResolution(instance.bin().size, sizes);
}

HeightmapRules RulesFor(const BinType& bin, const PackingOptions& options,
                        const HeightmapParams& params) {
  return {{params.c, params.beta}, params.candidates, options.min_support, bin.max_weight};
}

class HeightmapOnline final : public OnlineBins<HeightmapBin> {
 public:
  HeightmapOnline(const BinType& bin, const HeightmapRules& rules, Length resolution,
                  const StabilityContext* stability, double buffer)
      : OnlineBins(stability), bin_(bin), rules_(rules), resolution_(resolution), buffer_(buffer) {}

  int OpenBin() override { return Open(NewHeightmapBin(bin_, resolution_, stability_, buffer_)); }

  std::optional<OnlinePlacement> Propose(const ItemType& item, std::span<const ItemType>,
                                         std::span<const ItemType>) const override {
    const int index = IndexOf(item);
    if (index < 0) return std::nullopt;
    const std::vector<std::vector<Dims>> sets = OrientationSets(item);
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      if (!bins_[b].open) continue;
      if (auto p = PackWithFallback(bins_[b].state, sets, index, item.weight, rules_)) {
        return OnlinePlacement{static_cast<int>(b), p->at, p->size, p->support};
      }
    }
    return std::nullopt;
  }

  void Commit(const ItemType& item, const OnlinePlacement& p) override {
    PlaceInHeightmapBin(bins_.at(p.bin).state, BoxAt(p.at, p.size), IndexOf(item), item.weight);
  }
  const FreeSpace* Space(int) const override { return nullptr; }  // it keeps a heightmap

 private:
  BinType bin_;
  HeightmapRules rules_;
  Length resolution_;
  double buffer_;
};

}  // namespace

Result<std::vector<PackedBin>> PackHeightmap(const Instance& instance,
                                             const std::vector<Unit>& given,
                                             const StabilityContext& stability, RunControl& control,
                                             const HeightmapParams& params) {
  if (HasShapes(instance.items())) return PackShapedHeightmap(instance, given, control, params);
  std::vector<Unit> rest = given;
  if (instance.options().sort_items) {
    SortByBaseAreaThenHeight(instance, rest);
    KeepPickClassOrder(instance, rest);
  }
  const HeightmapRules rules = RulesFor(instance.bin(), instance.options(), params);
  const Length resolution = ResolutionFor(instance, params);
  const StabilityContext* filter = stability.strict() ? &stability : nullptr;
  std::vector<std::vector<std::vector<Dims>>> sets(instance.items().size());
  for (std::size_t i = 0; i < sets.size(); ++i) sets[i] = OrientationSets(instance.items()[i]);

  return PackOneBinAtATime(
      instance, std::move(rest), control,
      [&] {
        return NewHeightmapBin(instance.bin(), resolution, filter, instance.options().buffer);
      },
      [&](HeightmapBin& bin, const Unit& u, bool first) -> std::optional<Placement> {
        const ItemType& item = instance.items()[u.item];
        const auto& all = sets[u.item];  // Algorithm 6: the upright set first, then every one
        const std::vector<Dims>& set = first ? all.front() : all.back();
        auto p = PackOneItem(bin, set, u.item, item.weight, rules);
        if (!p) return std::nullopt;
        PlaceInHeightmapBin(bin, BoxAt(p->at, p->size), u.item, item.weight);
        return Placement{u.item, u.unit, p->at, p->size, 0, p->support};
      });
}

std::unique_ptr<OnlinePlanner> MakeHeightmapOnline(const BinType& bin,
                                                   const PackingOptions& options) {
  const HeightmapParams params;
  // Without the items the resolution cannot follow their sizes: kAutoHeightmapCells cells
  // along the longer side (a 1-tick item makes the gcd 1, so AutoResolution only coarsens).
  const Length resolution = AutoResolution(bin.size, {{1, 1, 1}});
  return std::make_unique<HeightmapOnline>(bin, RulesFor(bin, options, params), resolution, nullptr,
                                           options.buffer);
}

std::unique_ptr<OnlinePlanner> MakeHeightmapOnline(const StabilityContext& stability,
                                                   const HeightmapParams& params) {
  const Instance& in = stability.instance();
  return std::make_unique<HeightmapOnline>(in.bin(), RulesFor(in.bin(), in.options(), params),
                                           ResolutionFor(in, params), &stability,
                                           in.options().buffer);
}

}  // namespace jp
