#include "core/planners/layered/guillotine.h"

namespace jp::layered {

GuillotineTree::GuillotineTree(Length width, Length height) : width_(width), height_(height) {
  nodes_.push_back({{0, 0, width, height}, true});
}

std::optional<int> GuillotineTree::Insert(Length w, Length h, bool may_turn) {
  int best = -1;
  bool turned = false;
  for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
    const Node& node = nodes_[n];
    if (node.placed >= 0) continue;
    const Rect& r = node.region;
    const bool fits = w <= r.w && h <= r.h;
    const bool fits_turned = may_turn && h <= r.w && w <= r.h;
    if (!fits && !fits_turned) continue;
    if (best >= 0) {
      const Rect& b = nodes_[best].region;
      if (r.y > b.y || (r.y == b.y && r.x >= b.x)) continue;  // not more upper-left
    }
    best = n;
    turned = !fits;
  }
  if (best < 0) return std::nullopt;
  if (turned) std::swap(w, h);
  Split(best, w, h);
  return static_cast<int>(placed_.size()) - 1;
}

void GuillotineTree::Split(int n, Length w, Length h) {
  const Rect r = nodes_[n].region;
  const bool row = nodes_[n].row;
  nodes_[n].placed = static_cast<int>(placed_.size());
  placed_.push_back({r.x, r.y, w, h});
  covered_ += w * h;
  // Row node: right = the rest of this row's band, below = the next row (full width).
  // Column node: right = the rest of the band (full height), below = a stack under this one.
  const Rect right = row ? Rect{r.x + w, r.y, r.w - w, h} : Rect{r.x + w, r.y, r.w - w, r.h};
  const Rect below = row ? Rect{r.x, r.y + h, r.w, r.h - h} : Rect{r.x, r.y + h, w, r.h - h};
  if (right.w > 0 && right.h > 0) {
    nodes_[n].right = static_cast<int>(nodes_.size());
    nodes_.push_back({right, false});
  }
  if (below.w > 0 && below.h > 0) {
    nodes_[n].below = static_cast<int>(nodes_.size());
    nodes_.push_back({below, row});
  }
}

}  // namespace jp::layered
