#include "core/planners/layered/pallet_stack.h"

#include <algorithm>
#include <memory>

#include "core/planners/online.h"
#include "core/space/bin_contents.h"

namespace jp::layered {

namespace {

// One pallet being loaded: every placement checked as it is made.
class PalletLoad {
 public:
  PalletLoad(const StabilityContext& stability, const std::vector<Article>& articles)
      : stability_(stability),
        articles_(articles),
        bin_(stability.instance().bin()),
        contents_(DeckOf(bin_)),
        filter_(&stability),
        strict_(stability.strict()),
        buffer_(stability.instance().options().buffer) {}

  // Places the article's box with its base at `z` if every rule holds. `rect` is the article's
  // footprint as laid out (its reservation with a buffer: the real box sits inside it).
  bool TryPlace(int article, const Rect& rect, Length z) {
    const Article& a = articles_[article];
    Dims real{rect.w, rect.h, a.height};
    Point offset{0, 0, 0};
    if (buffer_ > 0) {
      const bool turned = rect.w != a.length;
      real = {turned ? a.real_width : a.real_length, turned ? a.real_length : a.real_width,
              a.height};
      offset = ReservationOffset(real, buffer_);
    }
    const Box box = BoxAt({rect.x + offset.x, rect.y + offset.y, z}, real);
    const Box reservation = ReservationFor(box);
    const Length ox = bin_.is_pallet() ? bin_.overhang[0] : 0;
    const Length oy = bin_.is_pallet() ? bin_.overhang[1] : 0;
    if (reservation.lo.x < -ox || reservation.lo.y < -oy || reservation.hi.x > bin_.size[0] + ox ||
        reservation.hi.y > bin_.size[1] + oy || box.hi.z > bin_.size[2]) {
      return false;
    }
    if (contents_.weight() + a.weight > bin_.max_weight) return false;
    if (contents_.Collides(reservation)) return false;
    const double support = contents_.SupportFraction(box);
    if (support < stability_.instance().options().min_support) return false;
    if (strict_ && !filter_.Admits(box, a.item)) return false;
    Add(article, box, support);
    return true;
  }

  void Add(int article, const Box& box, double support) {
    const Article& a = articles_[article];
    contents_.Add(box, a.weight, ReservationFor(box));
    if (strict_) filter_.Add(box, a.item);
    bin_out_.placements.push_back({a.item, a.unit, box.lo,
                                   Dims{box.hi.x - box.lo.x, box.hi.y - box.lo.y, a.height}, 0,
                                   support});
    placed_.push_back(article);
    top_ = std::max(top_, box.hi.z);
  }

  // Places the layer's boxes at z; returns the height the layer reached (z if none stood).
  Length PlaceLayer(const Layer& layer, Length z) {
    Length reached = z;
    for (const LayerBox& b : layer.boxes) {
      if (TryPlace(b.article, b.rect, z))
        reached = std::max(reached, z + articles_[b.article].height);
    }
    return reached;
  }

  // Jampack's first fit on this pallet as it stands, for `rest` in Jampack's order.
  void JampackRest(std::vector<int> rest, Deadline deadline) {
    const auto& items = stability_.instance().items();
    std::stable_sort(rest.begin(), rest.end(), [&](int x, int y) {
      const Dims& dx = items[articles_[x].item].size;
      const Dims& dy = items[articles_[y].item].size;
      if (BaseArea(dx) != BaseArea(dy)) return BaseArea(dx) > BaseArea(dy);
      return dx[2] < dy[2];
    });
    std::unique_ptr<OnlinePlanner> jampack = MakeJampackOnline(stability_);
    const int bin = jampack->OpenBin();
    for (const Placement& p : bin_out_.placements) {
      jampack->Commit(items[p.item], {bin, p.position, p.size, p.support});
    }
    for (int article : rest) {
      if (std::chrono::steady_clock::now() > deadline) return;
      const ItemType& item = items[articles_[article].item];
      std::optional<OnlinePlacement> at = jampack->Propose(item, {}, {});
      if (!at) continue;
      jampack->Commit(item, *at);
      const Box box = BoxAt(at->at, at->size);
      contents_.Add(box, articles_[article].weight, ReservationFor(box));
      if (strict_) filter_.Add(box, articles_[article].item);
      bin_out_.placements.push_back(
          {articles_[article].item, articles_[article].unit, at->at, at->size, 0, at->support});
      placed_.push_back(article);
      top_ = std::max(top_, box.hi.z);
    }
  }

  const std::vector<int>& placed() const { return placed_; }
  PackedBin& bin() { return bin_out_; }

 private:
  Box ReservationFor(const Box& box) const {
    return buffer_ > 0 ? ReservationOf(box, buffer_) : box;
  }

  const StabilityContext& stability_;
  const std::vector<Article>& articles_;
  const BinType& bin_;
  BinContents contents_;
  BinStability filter_;
  bool strict_;
  double buffer_;
  PackedBin bin_out_;
  std::vector<int> placed_;
  Length top_ = 0;
};

bool LayerFits(const std::vector<Article>& articles, const Layer& layer, std::size_t count,
               Length z, Length max_z) {
  if (layer.boxes.size() != count) return false;
  for (const LayerBox& b : layer.boxes) {
    if (z + articles[b.article].height > max_z) return false;
  }
  return true;
}

// The layer moved so that its boxes' bounding rectangle is centred on the deck.
void Centre(Layer& layer, Length deck_x, Length deck_y) {
  if (layer.boxes.empty()) return;
  Length x0 = deck_x, y0 = deck_y, x1 = 0, y1 = 0;
  for (const LayerBox& b : layer.boxes) {
    x0 = std::min(x0, b.rect.x);
    y0 = std::min(y0, b.rect.y);
    x1 = std::max(x1, b.rect.x + b.rect.w);
    y1 = std::max(y1, b.rect.y + b.rect.h);
  }
  const Length dx = (deck_x - (x1 - x0)) / 2 - x0, dy = (deck_y - (y1 - y0)) / 2 - y0;
  for (LayerBox& b : layer.boxes) {
    b.rect.x += dx;
    b.rect.y += dy;
  }
}

std::vector<int> Without(const std::vector<int>& from, const std::vector<int>& sorted_out) {
  std::vector<int> out;
  for (int a : from) {
    if (!std::binary_search(sorted_out.begin(), sorted_out.end(), a)) out.push_back(a);
  }
  return out;
}

// Loads one pallet with some of `remaining`; returns the pallet (possibly empty).
PackedBin LoadPallet(const StabilityContext& stability, const std::vector<Article>& articles,
                     const std::vector<int>& remaining, const Variant& v,
                     const LayeredParams& params, Deadline deadline, std::vector<int>& placed) {
  const Instance& instance = stability.instance();
  // Layers are laid out on [0, deck_x) x [0, deck_y) and moved by (-over_x, -over_y): the deck,
  // or with Variant::use_overhang the deck and its overhang.
  const Length over_x = v.use_overhang ? instance.bin().overhang[0] : 0;
  const Length over_y = v.use_overhang ? instance.bin().overhang[1] : 0;
  const Length deck_x = instance.bin().size[0] + 2 * over_x;
  const Length deck_y = instance.bin().size[1] + 2 * over_y;
  const Length max_z = instance.bin().size[2];
  const double full_area = params.layer_fill * static_cast<double>(deck_x * deck_y);
  LayerShape rest_shape = v.shape;  // incomplete and mixed layers stay packed at their corner
  rest_shape.spread = false;

  std::vector<Layer> full, incomplete;
  for (std::vector<int> group : GroupByHeight(articles, remaining, params.height_tolerance)) {
    SortArticles(articles, v.sort, group);
    while (!group.empty()) {
      Layer layer = BuildLayer(articles, group, deck_x, deck_y, v.shape);
      if (layer.boxes.empty() || static_cast<double>(layer.covered) < full_area) break;
      if (v.heavy_centre) HeavyTowardCentre(articles, deck_x, deck_y, layer);
      std::vector<int> used;
      for (const LayerBox& b : layer.boxes) used.push_back(b.article);
      std::sort(used.begin(), used.end());
      group = Without(group, used);
      full.push_back(std::move(layer));
    }
    while (!v.jampack_rest && !group.empty()) {
      Layer layer = BuildLayer(articles, group, deck_x, deck_y, rest_shape);
      if (layer.boxes.empty()) break;
      std::vector<int> used;
      for (const LayerBox& b : layer.boxes) used.push_back(b.article);
      std::sort(used.begin(), used.end());
      group = Without(group, used);
      incomplete.push_back(std::move(layer));
    }
  }
  auto most_covered = [](const Layer& a, const Layer& b) {
    return a.covered != b.covered ? a.covered > b.covered : a.weight > b.weight;
  };
  std::stable_sort(full.begin(), full.end(), most_covered);
  std::stable_sort(incomplete.begin(), incomplete.end(), most_covered);

  if (v.centre_rest) {
    for (Layer& layer : incomplete) Centre(layer, deck_x, deck_y);
  }
  if (v.cross_layers) {
    // A quarter turn if the layer's articles still fit so, else a half turn (which shifts an
    // unspread layer by its slack, so boxes straddle the joints below all the same).
    for (std::size_t k = 1; k < full.size(); k += 2) {
      std::vector<int> same;
      for (const LayerBox& b : full[k].boxes) same.push_back(b.article);
      for (int extra : {1, 2}) {
        LayerShape crossed = v.shape;
        crossed.pallet_turns = (crossed.pallet_turns + extra) % 4;
        Layer turned = BuildLayer(articles, same, deck_x, deck_y, crossed);
        if (turned.boxes.size() != same.size()) continue;
        if (v.heavy_centre) HeavyTowardCentre(articles, deck_x, deck_y, turned);
        full[k] = std::move(turned);
        break;
      }
    }
  }

  if (over_x > 0 || over_y > 0) {
    for (std::vector<Layer>* layers : {&full, &incomplete}) {
      for (Layer& layer : *layers) {
        for (LayerBox& b : layer.boxes) {
          b.rect.x -= over_x;
          b.rect.y -= over_y;
        }
      }
    }
  }
  PalletLoad load(stability, articles);
  Length z = 0;
  for (const Layer& layer : full) {
    if (std::chrono::steady_clock::now() > deadline) return {};
    if (z + layer.height > max_z) continue;
    z = load.PlaceLayer(layer, z);
  }
  for (std::size_t k = 0; k < incomplete.size(); ++k) {
    if (std::chrono::steady_clock::now() > deadline) return {};
    // Once the rest fits next to each other, it is the last (mixed) layer.
    std::vector<int> rest;
    for (std::size_t j = k; j < incomplete.size(); ++j) {
      for (const LayerBox& b : incomplete[j].boxes) rest.push_back(b.article);
    }
    SortArticles(articles, v.sort, rest);
    Layer mixed = BuildLayer(articles, rest, deck_x, deck_y, rest_shape);
    if (v.centre_rest) Centre(mixed, deck_x, deck_y);
    for (LayerBox& b : mixed.boxes) {
      b.rect.x -= over_x;
      b.rect.y -= over_y;
    }
    if (LayerFits(articles, mixed, rest.size(), z, max_z)) {
      z = load.PlaceLayer(mixed, z);
      break;
    }
    if (z + incomplete[k].height > max_z) continue;
    z = load.PlaceLayer(incomplete[k], z);
  }
  std::vector<int> done = load.placed();
  std::sort(done.begin(), done.end());
  load.JampackRest(Without(remaining, done), deadline);
  placed = load.placed();
  return std::move(load.bin());
}

}  // namespace

std::optional<std::vector<PackedBin>> StackPallets(const StabilityContext& stability,
                                                   const std::vector<Article>& articles,
                                                   const Variant& variant,
                                                   const LayeredParams& params, Deadline deadline) {
  std::vector<PackedBin> pallets;
  std::vector<int> remaining(articles.size());
  for (int k = 0; k < static_cast<int>(articles.size()); ++k) remaining[k] = k;
  while (!remaining.empty()) {
    std::vector<int> placed;
    PackedBin pallet =
        LoadPallet(stability, articles, remaining, variant, params, deadline, placed);
    if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
    // Every unit stands alone on an empty pallet (Optimize's filter), and Jampack's first fit
    // takes the first remaining one at least; an empty pallet would loop forever.
    if (placed.empty()) return std::nullopt;
    std::sort(placed.begin(), placed.end());
    remaining = Without(remaining, placed);
    pallets.push_back(std::move(pallet));
  }
  return pallets;
}

}  // namespace jp::layered
