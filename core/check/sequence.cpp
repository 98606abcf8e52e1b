#include "core/check/sequence.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <queue>
#include <tuple>

namespace jp {

namespace {

Length Top(const Placement& p) { return p.position.z + p.size[2]; }

// A bucket grid over the xy plane: neighbour queries look only at items in nearby cells, so a
// bin with thousands of items does not cost all pairs. Cells are about one median item wide;
// each cell keeps its items sorted by top, so queries walk only the heights they need.
class FootprintGrid {
 public:
  explicit FootprintGrid(const std::vector<Placement>& ps) {
    const int n = static_cast<int>(ps.size());
    Length max_x = 1, max_y = 1;
    std::vector<Length> dx, dy;
    dx.reserve(n);
    dy.reserve(n);
    for (const Placement& p : ps) {
      ox_ = std::min(ox_, p.position.x);
      oy_ = std::min(oy_, p.position.y);
      max_x = std::max(max_x, p.position.x + p.size[0]);
      max_y = std::max(max_y, p.position.y + p.size[1]);
      dx.push_back(std::max<Length>(1, p.size[0]));
      dy.push_back(std::max<Length>(1, p.size[1]));
    }
    nx_ = Divisions(max_x - ox_, dx);
    ny_ = Divisions(max_y - oy_, dy);
    // At most about 4 cells per item, so the grid never dwarfs the input.
    const std::int64_t cap = std::max<std::int64_t>(1, 4 * static_cast<std::int64_t>(n));
    while (static_cast<std::int64_t>(nx_) * ny_ > cap) {
      if (nx_ >= ny_) nx_ = (nx_ + 1) / 2;
      else ny_ = (ny_ + 1) / 2;
    }
    cw_ = (max_x - ox_ + nx_ - 1) / nx_;
    ch_ = (max_y - oy_ + ny_ - 1) / ny_;
    cells_.resize(static_cast<std::size_t>(nx_) * ny_);
    for (int i = 0; i < n; ++i) {
      const Placement& p = ps[i];
      ForEachCell(p.position.x, p.position.x + p.size[0], p.position.y, p.position.y + p.size[1],
                  [&](std::size_t c) {
                    cells_[c].items.push_back(i);
                    cells_[c].tallest = std::max(cells_[c].tallest, p.size[2]);
                  });
    }
    for (Cell& cell : cells_) {
      std::sort(cell.items.begin(), cell.items.end(), [&](int a, int b) {
        return std::make_pair(Top(ps[a]), a) < std::make_pair(Top(ps[b]), b);
      });
      for (int i : cell.items) cell.tops.push_back(Top(ps[i]));
    }
  }

  // Calls f(j) for every item in a cell meeting [x0,x1) x [y0,y1) whose z extent may meet
  // [z0, z1) (a superset: tops in (z0, z1 + tallest in the cell)); j may repeat.
  template <typename F>
  void ForEachNear(Length x0, Length x1, Length y0, Length y1, Length z0, Length z1, F f) const {
    ForEachCell(x0, x1, y0, y1, [&](std::size_t c) {
      const Cell& cell = cells_[c];
      auto k = std::upper_bound(cell.tops.begin(), cell.tops.end(), z0) - cell.tops.begin();
      const Length limit = z1 + cell.tallest;
      for (; k < static_cast<std::ptrdiff_t>(cell.items.size()) && cell.tops[k] < limit; ++k) {
        f(cell.items[k]);
      }
    });
  }

  // Calls f(j) for the items in cells meeting [x0,x1) x [y0,y1) with top <= z, highest top
  // first, while f returns true; j may repeat.
  template <typename F>
  void ForEachBelowDescending(Length x0, Length x1, Length y0, Length y1, Length z, F f) const {
    using Cursor = std::tuple<Length, std::size_t, std::ptrdiff_t>;  // top, cell, index
    std::priority_queue<Cursor> next;
    ForEachCell(x0, x1, y0, y1, [&](std::size_t c) {
      const Cell& cell = cells_[c];
      auto k = std::upper_bound(cell.tops.begin(), cell.tops.end(), z) - cell.tops.begin() - 1;
      if (k >= 0) next.emplace(cell.tops[k], c, k);
    });
    while (!next.empty()) {
      auto [top, c, k] = next.top();
      next.pop();
      if (!f(cells_[c].items[k])) return;
      if (k > 0) next.emplace(cells_[c].tops[k - 1], c, k - 1);
    }
  }

 private:
  struct Cell {
    std::vector<int> items;  // by top, ascending
    std::vector<Length> tops;
    Length tallest = 0;
  };

  static int Divisions(Length span, std::vector<Length>& sizes) {
    if (sizes.empty()) return 1;
    auto mid = sizes.begin() + sizes.size() / 2;
    std::nth_element(sizes.begin(), mid, sizes.end());
    return static_cast<int>(std::clamp<Length>(span / *mid, 1, 1024));
  }
  int CellOf(Length v, Length origin, Length width, int count) const {
    return static_cast<int>(std::clamp<Length>((v - origin) / width, 0, count - 1));
  }
  // Calls f(cell index) for each cell meeting [x0,x1) x [y0,y1).
  template <typename F>
  void ForEachCell(Length x0, Length x1, Length y0, Length y1, F f) const {
    if (x1 <= x0 || y1 <= y0) return;
    const int cx0 = CellOf(x0, ox_, cw_, nx_), cx1 = CellOf(x1 - 1, ox_, cw_, nx_);
    const int cy0 = CellOf(y0, oy_, ch_, ny_), cy1 = CellOf(y1 - 1, oy_, ch_, ny_);
    for (int cx = cx0; cx <= cx1; ++cx) {
      for (int cy = cy0; cy <= cy1; ++cy) f(static_cast<std::size_t>(cx) * ny_ + cy);
    }
  }

  Length ox_ = 0, oy_ = 0, cw_ = 1, ch_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<Cell> cells_;
};

struct Rect {
  Length x0, x1, y0, y1;
};

Rect FootprintOf(const Placement& p) {
  return {p.position.x, p.position.x + p.size[0], p.position.y, p.position.y + p.size[1]};
}

bool RectsMeet(const Rect& a, const Rect& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

bool IntervalsMeet(Length a0, Length a1, Length b0, Length b1) { return a0 < b1 && b0 < a1; }

// Removes `cut` from the set of disjoint rectangles `region`; true if `cut` met any of them.
bool Subtract(std::vector<Rect>& region, const Rect& cut) {
  if (std::none_of(region.begin(), region.end(),
                   [&](const Rect& r) { return RectsMeet(r, cut); })) {
    return false;
  }
  bool met = false;
  std::vector<Rect> out;
  for (const Rect& r : region) {
    if (!RectsMeet(r, cut)) {
      out.push_back(r);
      continue;
    }
    met = true;
    if (r.x0 < cut.x0) out.push_back({r.x0, cut.x0, r.y0, r.y1});
    if (cut.x1 < r.x1) out.push_back({cut.x1, r.x1, r.y0, r.y1});
    const Length mx0 = std::max(r.x0, cut.x0), mx1 = std::min(r.x1, cut.x1);
    if (r.y0 < cut.y0) out.push_back({mx0, mx1, r.y0, cut.y0});
    if (cut.y1 < r.y1) out.push_back({mx0, mx1, cut.y1, r.y1});
  }
  region = std::move(out);
  return met;
}

// The DAG's edges. Vertical: every lower item whose footprint overlaps must come first; to keep
// the graph small only the items visible from v's base looking down are linked, which implies
// the rest transitively (a hidden lower item is below the visible item that hides it). Side:
// items touching v's -x or -y face with positive-area contact.
std::vector<std::vector<int>> BuildEdges(const std::vector<Placement>& ps, bool with_sides) {
  const int n = static_cast<int>(ps.size());
  std::vector<std::vector<int>> succ(n);
  FootprintGrid grid(ps);
  std::vector<int> stamp(n, -1);
  std::vector<Rect> region;
  for (int v = 0; v < n; ++v) {
    const Placement& pv = ps[v];
    const Rect fv = FootprintOf(pv);
    // Looking down from v's base, highest tops first, until all of the base is seen.
    region.assign(1, fv);
    grid.ForEachBelowDescending(fv.x0, fv.x1, fv.y0, fv.y1, pv.position.z, [&](int j) {
      if (j == v || stamp[j] == v) return true;
      stamp[j] = v;
      if (Subtract(region, FootprintOf(ps[j]))) succ[j].push_back(v);
      return !region.empty();
    });
    if (!with_sides) continue;
    const Length vz0 = pv.position.z, vz1 = Top(pv);
    // Items whose +x face is v's -x face live in the cells just left of v.lo.x; likewise for y.
    grid.ForEachNear(fv.x0 - 1, fv.x0, fv.y0, fv.y1, vz0, vz1, [&](int j) {
      const Placement& pj = ps[j];
      if (j != v && pj.position.x + pj.size[0] == fv.x0 &&
          IntervalsMeet(pj.position.y, pj.position.y + pj.size[1], fv.y0, fv.y1) &&
          IntervalsMeet(pj.position.z, Top(pj), vz0, vz1) && stamp[j] != n + v) {
        stamp[j] = n + v;
        succ[j].push_back(v);
      }
    });
    grid.ForEachNear(fv.x0, fv.x1, fv.y0 - 1, fv.y0, vz0, vz1, [&](int j) {
      const Placement& pj = ps[j];
      if (j != v && pj.position.y + pj.size[1] == fv.y0 &&
          IntervalsMeet(pj.position.x, pj.position.x + pj.size[0], fv.x0, fv.x1) &&
          IntervalsMeet(pj.position.z, Top(pj), vz0, vz1) && stamp[j] != 2 * n + v) {
        stamp[j] = 2 * n + v;
        succ[j].push_back(v);
      }
    });
  }
  return succ;
}

// Kahn's algorithm, lowest (z, y, x) first among the ready items; empty if there is a cycle.
std::vector<int> TopologicalOrder(const std::vector<Placement>& ps,
                                  const std::vector<std::vector<int>>& succ) {
  const int n = static_cast<int>(ps.size());
  std::vector<int> indegree(n, 0);
  for (const auto& out : succ) {
    for (int v : out) ++indegree[v];
  }
  using Key = std::tuple<Length, Length, Length, int>;
  auto key = [&](int i) { return Key{ps[i].position.z, ps[i].position.y, ps[i].position.x, i}; };
  std::priority_queue<Key, std::vector<Key>, std::greater<Key>> ready;
  for (int i = 0; i < n; ++i) {
    if (indegree[i] == 0) ready.push(key(i));
  }
  std::vector<int> order;
  order.reserve(n);
  while (!ready.empty()) {
    const int u = std::get<3>(ready.top());
    ready.pop();
    order.push_back(u);
    for (int v : succ[u]) {
      if (--indegree[v] == 0) ready.push(key(v));
    }
  }
  if (static_cast<int>(order.size()) != n) order.clear();
  return order;
}

}  // namespace

std::vector<int> PlacementOrder(const std::vector<Placement>& placements) {
  if (placements.empty()) return {};
  std::vector<int> order = TopologicalOrder(placements, BuildEdges(placements, true));
  if (order.empty()) {
    // Side edges made a cycle; vertical edges alone always form a DAG (they go up in z).
    order = TopologicalOrder(placements, BuildEdges(placements, false));
  }
  return order;
}

bool IsTopDownBuildable(const std::vector<Placement>& placements) {
  // Enough to check the items visible looking down from each base: an item hidden behind a
  // visible one is below it, so its order follows by transitivity. This keeps a tall stack
  // linear where an all-pairs test would be quadratic.
  const int n = static_cast<int>(placements.size());
  FootprintGrid grid(placements);
  std::vector<int> stamp(n, -1);
  std::vector<Rect> region;
  for (int v = 0; v < n; ++v) {
    const Placement& pv = placements[v];
    const Rect fv = FootprintOf(pv);
    bool ok = true;
    region.assign(1, fv);
    grid.ForEachBelowDescending(fv.x0, fv.x1, fv.y0, fv.y1, pv.position.z, [&](int j) {
      if (j == v || stamp[j] == v) return true;
      stamp[j] = v;
      if (Subtract(region, FootprintOf(placements[j])) && placements[j].sequence >= pv.sequence) {
        ok = false;
      }
      return ok && !region.empty();
    });
    if (!ok) return false;
  }
  return true;
}

}  // namespace jp
