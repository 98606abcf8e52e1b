#include "core/planners/layered/spreading.h"

namespace jp::layered {

namespace {

// Offsets of `count` blocks of the given total extent spread over `room`: the first at 0, the
// last at the end, equal gaps (the remainder one tick each to the first gaps). One block: 0.
std::vector<Length> JustifiedStarts(const std::vector<Length>& extents, Length room) {
  std::vector<Length> starts(extents.size(), 0);
  Length used = 0;
  for (Length e : extents) used += e;
  const Length gaps = static_cast<Length>(extents.size()) - 1;
  const Length slack = room - used;
  Length at = 0;
  for (std::size_t k = 0; k < extents.size(); ++k) {
    starts[k] = at;
    at += extents[k];
    if (gaps > 0 && static_cast<Length>(k) < gaps) {
      at += slack / gaps + (static_cast<Length>(k) < slack % gaps ? 1 : 0);
    }
  }
  return starts;
}

// Moves every rectangle of `node`'s subtree by (dx, dy).
void Shift(const GuillotineTree& tree, int node, Length dx, Length dy, std::vector<Rect>& out) {
  if (node < 0) return;
  const GuillotineTree::Node& n = tree.nodes()[node];
  if (n.placed < 0) return;
  out[n.placed].x += dx;
  out[n.placed].y += dy;
  Shift(tree, n.right, dx, dy, out);
  Shift(tree, n.below, dx, dy, out);
}

}  // namespace

std::vector<Rect> Spread(const GuillotineTree& tree) {
  std::vector<Rect> out = tree.placed();
  const auto& nodes = tree.nodes();
  auto occupied = [&](int n) { return n >= 0 && nodes[n].placed >= 0; };
  // Rows: the root and the occupied row nodes below it; a row's band is its first rectangle's
  // height (its column nodes' regions have exactly that height).
  std::vector<int> rows;
  for (int n = 0; occupied(n); n = nodes[n].below) rows.push_back(n);
  std::vector<Length> band;
  for (int r : rows) band.push_back(tree.placed()[nodes[r].placed].h);
  const std::vector<Length> row_y = JustifiedStarts(band, tree.height());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    // Columns: the row's own rectangle, then the occupied column nodes along `right`; a column
    // is as wide as its top rectangle (its stack below is no wider).
    std::vector<int> columns;
    for (int n = rows[k]; occupied(n); n = nodes[n].right) columns.push_back(n);
    std::vector<Length> widths;
    for (int c : columns) widths.push_back(tree.placed()[nodes[c].placed].w);
    const std::vector<Length> column_x = JustifiedStarts(widths, tree.width());
    const Length dy = row_y[k] - nodes[rows[k]].region.y;
    for (std::size_t j = 0; j < columns.size(); ++j) {
      const GuillotineTree::Node& c = nodes[columns[j]];
      const Length dx = column_x[j] - c.region.x;
      out[c.placed].x += dx;
      out[c.placed].y += dy;
      // The row's first column has the next row below it, not a stack of its own.
      if (j > 0) Shift(tree, c.below, dx, dy, out);
    }
  }
  return out;
}

}  // namespace jp::layered
