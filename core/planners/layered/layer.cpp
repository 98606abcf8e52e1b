#include "core/planners/layered/layer.h"

#include <algorithm>
#include <map>
#include <tuple>

#include "core/planners/layered/spreading.h"

namespace jp::layered {

std::vector<Article> MakeArticles(const Instance& instance, const std::vector<Unit>& units) {
  const BinType& bin = instance.bin();
  std::vector<Article> out;
  out.reserve(units.size());
  std::map<int, Article> by_item;  // the shape depends on the item only
  for (const Unit& u : units) {
    auto known = by_item.find(u.item);
    if (known == by_item.end()) {
      const ItemType& item = instance.items()[u.item];
      const std::vector<Dims> allowed = AllowedOrientations(item);
      const double buffer = instance.options().buffer;
      auto laid_out = [buffer](const Dims& d) { return buffer > 0 ? ReservedSize(d, buffer) : d; };
      auto fits = [&](const Dims& real) {
        const Dims d = laid_out(real);
        return d[2] <= bin.size[2] && ((d[0] <= bin.size[0] && d[1] <= bin.size[1]) ||
                                       (d[1] <= bin.size[0] && d[0] <= bin.size[1]));
      };
      const Dims* chosen = nullptr;
      for (const Dims& d : allowed) {
        if (!fits(d)) continue;
        if (d[2] == item.size[2]) {  // upright as given
          chosen = &d;
          break;
        }
        if (!chosen || d[2] < (*chosen)[2]) chosen = &d;
      }
      if (!chosen) chosen = &allowed.front();  // Optimize keeps units that fit no empty bin out
      Article a;
      a.item = u.item;
      const Dims footprint = laid_out(*chosen);
      a.length = footprint[0];
      a.width = footprint[1];
      a.real_length = (*chosen)[0];
      a.real_width = (*chosen)[1];
      a.height = (*chosen)[2];
      const Dims turned{(*chosen)[1], (*chosen)[0], (*chosen)[2]};
      a.may_turn = std::find(allowed.begin(), allowed.end(), turned) != allowed.end();
      a.weight = item.weight;
      known = by_item.emplace(u.item, a).first;
    }
    out.push_back(known->second);
    out.back().unit = u.unit;
  }
  return out;
}

std::vector<std::vector<int>> GroupByHeight(const std::vector<Article>& articles,
                                            const std::vector<int>& which, Length tolerance) {
  std::vector<int> sorted = which;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [&](int a, int b) { return articles[a].height > articles[b].height; });
  std::vector<std::vector<int>> groups;
  Length tallest = 0;
  for (int a : sorted) {
    if (groups.empty() || articles[a].height < tallest - tolerance) {
      groups.emplace_back();
      tallest = articles[a].height;
    }
    groups.back().push_back(a);
  }
  // Back to the given order within each group.
  for (auto& g : groups) std::sort(g.begin(), g.end());
  return groups;
}

void SortArticles(const std::vector<Article>& articles, SortKey key, std::vector<int>& which) {
  auto value = [&](const Article& a) -> double {
    switch (key) {
      case SortKey::kArea: return static_cast<double>(a.area());
      case SortKey::kLongest: return static_cast<double>(std::max(a.length, a.width));
      case SortKey::kWeight: return a.weight;
    }
    return 0;
  };
  std::stable_sort(which.begin(), which.end(), [&](int x, int y) {
    const double vx = value(articles[x]), vy = value(articles[y]);
    if (vx != vy) return vx > vy;
    return articles[x].area() > articles[y].area();
  });
}

namespace {

// A part of the (turned) deck: its place and whether its local x or y runs toward the origin,
// so that each part starts at the centre (halves: the centre line; quarters: the centre).
struct Part {
  Rect area;
  bool mirror_x = false, mirror_y = false;
};

std::vector<Part> PartsOf(Split split, Length w, Length h) {
  const Length half_w = w / 2, half_h = h / 2;
  switch (split) {
    case Split::kWhole: return {{{0, 0, w, h}}};
    case Split::kHalves:
      return {{{0, 0, half_w, h}, true, false}, {{half_w, 0, w - half_w, h}, false, false}};
    case Split::kQuarters:
      return {{{0, 0, half_w, half_h}, true, true},
              {{half_w, 0, w - half_w, half_h}, false, true},
              {{0, half_h, half_w, h - half_h}, true, false},
              {{half_w, half_h, w - half_w, h - half_h}, false, false}};
  }
  return {};
}

// A rectangle on the deck turned by `turns` quarter turns (size turned_w x turned_h) back on
// the deck itself (deck_x x deck_y).
Rect Unturn(const Rect& r, int turns, Length deck_x, Length deck_y) {
  switch (turns) {
    case 1: return {r.y, deck_y - (r.x + r.w), r.h, r.w};
    case 2: return {deck_x - (r.x + r.w), deck_y - (r.y + r.h), r.w, r.h};
    case 3: return {deck_x - (r.y + r.h), r.x, r.h, r.w};
    default: return r;
  }
}

}  // namespace

Layer BuildLayer(const std::vector<Article>& articles, const std::vector<int>& candidates,
                 Length deck_x, Length deck_y, const LayerShape& shape) {
  const bool odd = shape.pallet_turns % 2 == 1;
  const Length w = odd ? deck_y : deck_x, h = odd ? deck_x : deck_y;
  const std::vector<Part> parts = PartsOf(shape.split, w, h);
  std::vector<GuillotineTree> trees;
  for (const Part& p : parts) trees.emplace_back(p.area.w, p.area.h);
  std::vector<std::vector<int>> placed_articles(parts.size());  // per tree, index for index
  const int n_parts = static_cast<int>(parts.size());
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Article& a = articles[candidates[k]];
    // On a deck turned an odd number of times the given footprint reads turned.
    Length fw = odd ? a.width : a.length, fh = odd ? a.length : a.width;
    if (shape.turn_articles && a.may_turn) std::swap(fw, fh);
    for (int t = 0; t < n_parts; ++t) {
      const int part = (static_cast<int>(k) + t) % n_parts;
      if (trees[part].Insert(fw, fh, a.may_turn)) {
        placed_articles[part].push_back(candidates[k]);
        break;
      }
    }
  }
  Layer layer;
  for (int p = 0; p < n_parts; ++p) {
    const std::vector<Rect> rects = shape.spread ? Spread(trees[p]) : trees[p].placed();
    const Part& part = parts[p];
    for (std::size_t k = 0; k < rects.size(); ++k) {
      const Rect& r = rects[k];
      const Rect on_turned{part.area.x + (part.mirror_x ? part.area.w - (r.x + r.w) : r.x),
                           part.area.y + (part.mirror_y ? part.area.h - (r.y + r.h) : r.y), r.w,
                           r.h};
      const int article = placed_articles[p][k];
      layer.boxes.push_back({article, Unturn(on_turned, shape.pallet_turns, deck_x, deck_y)});
      layer.height = std::max(layer.height, articles[article].height);
      layer.covered += r.w * r.h;
      layer.weight += articles[article].weight;
    }
  }
  return layer;
}

void HeavyTowardCentre(const std::vector<Article>& articles, Length deck_x, Length deck_y,
                       Layer& layer) {
  // Same shape: same footprint as placed and the same article (sizes and turning rule), so any
  // of them may stand in any of those places.
  using Shape = std::tuple<Length, Length, Length, Length, Length, bool>;
  std::map<Shape, std::vector<int>> by_shape;  // -> indices into layer.boxes
  for (int k = 0; k < static_cast<int>(layer.boxes.size()); ++k) {
    const LayerBox& b = layer.boxes[k];
    const Article& a = articles[b.article];
    by_shape[{b.rect.w, b.rect.h, a.length, a.width, a.height, a.may_turn}].push_back(k);
  }
  auto distance = [&](const Rect& r) {  // squared, in half ticks
    const Length dx = 2 * r.x + r.w - deck_x, dy = 2 * r.y + r.h - deck_y;
    return dx * dx + dy * dy;
  };
  for (auto& [shape, boxes] : by_shape) {
    std::vector<Rect> places;
    std::vector<int> who;
    for (int k : boxes) {
      places.push_back(layer.boxes[k].rect);
      who.push_back(layer.boxes[k].article);
    }
    std::stable_sort(places.begin(), places.end(),
                     [&](const Rect& p, const Rect& q) { return distance(p) < distance(q); });
    std::stable_sort(who.begin(), who.end(),
                     [&](int p, int q) { return articles[p].weight > articles[q].weight; });
    for (std::size_t k = 0; k < boxes.size(); ++k) layer.boxes[boxes[k]] = {who[k], places[k]};
  }
}

}  // namespace jp::layered
