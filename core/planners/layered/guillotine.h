// One layer's 2D arrangement as the layered-palletizing paper builds it (Demisse et al., Section
// III-B): a guillotine tree over the layer's area. Each rectangle goes to the most upper-left
// empty leaf that holds it; the leaf becomes occupied and gets two empty children, the space to
// the right of the rectangle and the space below it.
//
// Two kinds of node keep the tree in rows, which the spreading step (spreading.h) relies on:
// a row node (the root and each node below a row node) cuts across the whole width first
// (right: the rest of the row's band; below: the next row); a column node (everything inside a
// row) cuts down first (right: the rest of the band; below: a stack under this rectangle only,
// as wide as it). So each row is a band of columns, and each column is as wide as its top
// rectangle.
#pragma once

#include <optional>
#include <vector>

#include "core/model/geometry.h"

namespace jp::layered {

// An axis-aligned rectangle [x, x + w) x [y, y + h); y grows "down" (the paper's picture).
struct Rect {
  Length x = 0, y = 0, w = 0, h = 0;
  friend bool operator==(const Rect&, const Rect&) = default;
};

class GuillotineTree {
 public:
  struct Node {
    Rect region;
    bool row = false;            // a row node (horizontal cut first), else a column node
    int placed = -1;             // index into placed(), -1: empty leaf
    int right = -1, below = -1;  // children (node indices), -1: none (a degenerate part)
  };

  GuillotineTree(Length width, Length height);

  // Puts a w x h rectangle (or h x w if `may_turn` and only that fits the leaf) into the empty
  // leaf with the least (y, x) that holds it, and returns its index in placed(); nullopt when
  // no leaf holds it.
  std::optional<int> Insert(Length w, Length h, bool may_turn);

  const std::vector<Rect>& placed() const { return placed_; }
  const std::vector<Node>& nodes() const { return nodes_; }
  Length width() const { return width_; }
  Length height() const { return height_; }
  Area covered() const { return covered_; }

 private:
  void Split(int node, Length w, Length h);

  Length width_, height_;
  std::vector<Node> nodes_;
  std::vector<Rect> placed_;
  Area covered_ = 0;
};

}  // namespace jp::layered
