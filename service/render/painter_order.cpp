#include "service/render/painter_order.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <queue>
#include <utility>

namespace jp::render {
namespace {

constexpr double kRelativeTolerance = 1e-9;

double Magnitude(const Cuboid& c) {
  double m = 1;
  for (int i = 0; i < 3; ++i) m = std::max({m, std::fabs(c.lo[i]), std::fabs(c.hi[i])});
  return m;
}

// The screen rectangle of a box's projection, in the unscaled isometric coordinates
// u = x - y, w = 2z - x - y (any linear map of the view plane does for overlap).
struct ScreenRect {
  double u0, u1, w0, w1;
};

ScreenRect RectOf(const Cuboid& c) {
  return {c.lo[0] - c.hi[1], c.hi[0] - c.lo[1], 2 * c.lo[2] - c.hi[0] - c.hi[1],
          2 * c.hi[2] - c.lo[0] - c.lo[1]};
}

// Pairs (i, j), i < j, whose screen rectangles overlap, from a uniform grid over the screen:
// each pair is reported once, by the cell holding the low corner of the rectangles' overlap.
void ForEachCandidatePair(const std::vector<Cuboid>& boxes,
                          const std::function<void(int, int)>& visit) {
  const int n = static_cast<int>(boxes.size());
  if (n < 2) return;
  std::vector<ScreenRect> rects(n);
  double u_min = INFINITY, u_max = -INFINITY, w_min = INFINITY, w_max = -INFINITY;
  std::vector<double> extents(n);
  for (int i = 0; i < n; ++i) {
    rects[i] = RectOf(boxes[i]);
    u_min = std::min(u_min, rects[i].u0);
    u_max = std::max(u_max, rects[i].u1);
    w_min = std::min(w_min, rects[i].w0);
    w_max = std::max(w_max, rects[i].w1);
    extents[i] = std::max(rects[i].u1 - rects[i].u0, rects[i].w1 - rects[i].w0);
  }
  // Cells about the size of a typical box, at most 1024 a side; coarser while the boxes would
  // cover more than 16 cells each on average (a few huge boxes among many small ones).
  std::nth_element(extents.begin(), extents.begin() + n / 2, extents.end());
  const double span = std::max({u_max - u_min, w_max - w_min, 1e-300});
  double cell = std::max(extents[n / 2], span / 1024);
  int cols = 1, rows = 1;
  auto cell_of = [&](double v, double v_min, int count) {
    return std::clamp(static_cast<int>((v - v_min) / cell), 0, count - 1);
  };
  for (;;) {
    cols = std::max(1, static_cast<int>(std::ceil((u_max - u_min) / cell)));
    rows = std::max(1, static_cast<int>(std::ceil((w_max - w_min) / cell)));
    std::int64_t entries = 0;
    for (const ScreenRect& r : rects) {
      entries += std::int64_t{cell_of(r.u1, u_min, cols) - cell_of(r.u0, u_min, cols) + 1} *
                 (cell_of(r.w1, w_min, rows) - cell_of(r.w0, w_min, rows) + 1);
    }
    if (entries <= 16 * std::int64_t{n} || (cols == 1 && rows == 1)) break;
    cell *= 2;
  }
  // Cells as one array of box indices (counting sort).
  std::vector<std::int64_t> start(std::size_t(cols) * rows + 1, 0);
  auto for_cells = [&](const ScreenRect& r, auto&& f) {
    const int c0 = cell_of(r.u0, u_min, cols), c1 = cell_of(r.u1, u_min, cols);
    const int r0 = cell_of(r.w0, w_min, rows), r1 = cell_of(r.w1, w_min, rows);
    for (int y = r0; y <= r1; ++y) {
      for (int x = c0; x <= c1; ++x) f(std::size_t(y) * cols + x);
    }
  };
  for (const ScreenRect& r : rects) for_cells(r, [&](std::size_t c) { ++start[c + 1]; });
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<int> members(start.back());
  std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
  for (int i = 0; i < n; ++i) for_cells(rects[i], [&](std::size_t c) { members[fill[c]++] = i; });
  for (std::size_t c = 0; c + 1 < start.size(); ++c) {
    for (std::int64_t a = start[c]; a < start[c + 1]; ++a) {
      for (std::int64_t b = a + 1; b < start[c + 1]; ++b) {
        const int i = members[a], j = members[b];
        const ScreenRect& p = rects[i];
        const ScreenRect& q = rects[j];
        if (p.u1 <= q.u0 || q.u1 <= p.u0 || p.w1 <= q.w0 || q.w1 <= p.w0) continue;
        const std::size_t first = std::size_t(cell_of(std::max(p.w0, q.w0), w_min, rows)) * cols +
                                  cell_of(std::max(p.u0, q.u0), u_min, cols);
        if (first == c) visit(std::min(i, j), std::max(i, j));
      }
    }
  }
}

// Strongly connected components with more than one member (iterative Tarjan) of the graph
// `after` restricted to the nodes with `alive`.
std::vector<std::vector<int>> Cycles(const std::vector<std::vector<int>>& after,
                                     const std::vector<bool>& alive) {
  const int n = static_cast<int>(after.size());
  std::vector<int> index(n, -1), low(n, 0);
  std::vector<bool> on_stack(n, false);
  std::vector<int> stack;
  std::vector<std::vector<int>> out;
  int counter = 0;
  std::vector<std::pair<int, std::size_t>> frames;  // node, next edge to follow
  for (int root = 0; root < n; ++root) {
    if (!alive[root] || index[root] >= 0) continue;
    frames.push_back({root, 0});
    index[root] = low[root] = counter++;
    stack.push_back(root);
    on_stack[root] = true;
    while (!frames.empty()) {
      auto& [v, next] = frames.back();
      if (next < after[v].size()) {
        const int w = after[v][next++];
        if (!alive[w]) continue;
        if (index[w] < 0) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = true;
          frames.push_back({w, 0});
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      const int done = v;
      frames.pop_back();
      if (!frames.empty()) low[frames.back().first] = std::min(low[frames.back().first], low[done]);
      if (low[done] != index[done]) continue;
      std::vector<int> component;
      int w;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = false;
        component.push_back(w);
      } while (w != done);
      if (component.size() > 1) out.push_back(std::move(component));
    }
  }
  return out;
}

double CornerKey(const Cuboid& c) { return c.lo[0] + c.lo[1] + c.lo[2]; }

// Cuts every member of `component` at every face plane of the others; empty when that would
// make more than kMaxCyclePieces pieces.
std::vector<PaintPiece> Refine(const std::vector<PaintPiece>& items,
                               const std::vector<int>& component) {
  std::array<std::vector<double>, 3> planes;
  for (int axis = 0; axis < 3; ++axis) {
    for (int m : component) {
      planes[axis].push_back(items[m].piece.lo[axis]);
      planes[axis].push_back(items[m].piece.hi[axis]);
    }
    std::sort(planes[axis].begin(), planes[axis].end());
    planes[axis].erase(std::unique(planes[axis].begin(), planes[axis].end()), planes[axis].end());
  }
  // The planes strictly inside [lo, hi] on an axis, with lo and hi themselves.
  auto cuts = [&](const Cuboid& c, int axis) {
    const double eps = kRelativeTolerance * Magnitude(c);
    std::vector<double> out = {c.lo[axis]};
    for (double p : planes[axis]) {
      if (p > c.lo[axis] + eps && p < c.hi[axis] - eps) out.push_back(p);
    }
    out.push_back(c.hi[axis]);
    return out;
  };
  std::size_t total = 0;
  for (int m : component) {
    std::size_t count = 1;
    for (int axis = 0; axis < 3; ++axis) count *= cuts(items[m].piece, axis).size() - 1;
    total += count;
    if (total > kMaxCyclePieces) return {};
  }
  std::vector<PaintPiece> pieces;
  for (int m : component) {
    const Cuboid& c = items[m].piece;
    const std::vector<double> xs = cuts(c, 0), ys = cuts(c, 1), zs = cuts(c, 2);
    for (std::size_t x = 0; x + 1 < xs.size(); ++x) {
      for (std::size_t y = 0; y + 1 < ys.size(); ++y) {
        for (std::size_t z = 0; z + 1 < zs.size(); ++z) {
          pieces.push_back(
              {items[m].box, {{xs[x], ys[y], zs[z]}, {xs[x + 1], ys[y + 1], zs[z + 1]}}});
        }
      }
    }
  }
  return pieces;
}

// One pass: a topological order of `items`, or, when the relation has cycles, the items with
// those cycles cut (`*cut` set) for another pass. `last_pass`: no more cutting; what the cycles
// leave is appended by CornerKey.
std::vector<PaintPiece> OrderPass(const std::vector<PaintPiece>& items, bool last_pass, bool* cut) {
  const int n = static_cast<int>(items.size());
  std::vector<Cuboid> cuboids(n);
  for (int i = 0; i < n; ++i) cuboids[i] = items[i].piece;
  std::vector<std::vector<int>> after(n);  // after[b]: the items to draw after b
  std::vector<int> indegree(n, 0);
  ForEachCandidatePair(cuboids, [&](int i, int j) {
    const int front = FrontOf(cuboids[i], cuboids[j]);
    if (front == 0) return;
    const int back_item = front > 0 ? j : i, front_item = front > 0 ? i : j;
    after[back_item].push_back(front_item);
    ++indegree[front_item];
  });
  // Kahn's algorithm; among the ready items the farthest corner first, for a stable picture.
  using Ready = std::pair<double, int>;
  std::priority_queue<Ready, std::vector<Ready>, std::greater<>> ready;
  for (int i = 0; i < n; ++i) {
    if (indegree[i] == 0) ready.push({CornerKey(cuboids[i]), i});
  }
  std::vector<PaintPiece> out;
  out.reserve(n);
  std::vector<bool> left(n, true);
  while (!ready.empty()) {
    const int v = ready.top().second;
    ready.pop();
    left[v] = false;
    out.push_back(items[v]);
    for (int w : after[v]) {
      if (--indegree[w] == 0) ready.push({CornerKey(cuboids[w]), w});
    }
  }
  if (static_cast<int>(out.size()) == n) return out;
  std::vector<std::vector<int>> cycles =
      last_pass ? std::vector<std::vector<int>>{} : Cycles(after, left);
  std::vector<bool> refined(n, false);
  std::vector<PaintPiece> pieces;
  for (const std::vector<int>& component : cycles) {
    std::vector<PaintPiece> cut_pieces = Refine(items, component);
    if (cut_pieces.empty()) continue;
    for (int m : component) refined[m] = true;
    pieces.insert(pieces.end(), cut_pieces.begin(), cut_pieces.end());
  }
  if (!pieces.empty()) {
    *cut = true;
    for (int i = 0; i < n; ++i) {
      if (!refined[i]) pieces.push_back(items[i]);
    }
    return pieces;
  }
  std::vector<int> rest;
  for (int i = 0; i < n; ++i) {
    if (left[i]) rest.push_back(i);
  }
  std::stable_sort(rest.begin(), rest.end(),
                   [&](int a, int b) { return CornerKey(cuboids[a]) < CornerKey(cuboids[b]); });
  for (int i : rest) out.push_back(items[i]);
  return out;
}

}  // namespace

int FrontOf(const Cuboid& a, const Cuboid& b) {
  const double eps = kRelativeTolerance * std::max(Magnitude(a), Magnitude(b));
  double t_lo = -INFINITY, t_hi = INFINITY;  // the ray parameters inside D = a - b
  for (int i = 0; i < 3; ++i) {
    t_lo = std::max(t_lo, a.lo[i] - b.hi[i]);
    t_hi = std::min(t_hi, a.hi[i] - b.lo[i]);
  }
  if (t_hi - t_lo <= eps) return 0;
  if (t_lo >= -eps) return 1;
  if (t_hi <= eps) return -1;
  // The boxes' interiors intersect (not a valid plan): the nearer centre in front.
  const double ca = a.lo[0] + a.hi[0] + a.lo[1] + a.hi[1] + a.lo[2] + a.hi[2];
  const double cb = b.lo[0] + b.hi[0] + b.lo[1] + b.hi[1] + b.lo[2] + b.hi[2];
  return ca >= cb ? 1 : -1;
}

std::vector<PaintPiece> PaintOrder(const std::vector<Cuboid>& boxes) {
  std::vector<PaintPiece> items(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) items[i] = {static_cast<int>(i), boxes[i]};
  // Cutting a component's pieces along its own planes leaves no cycle among them (header), and
  // pieces keep their boxes' relations to the rest: a second pass is always the last.
  for (int pass = 0; pass < 3; ++pass) {
    bool cut = false;
    std::vector<PaintPiece> next = OrderPass(items, pass == 2, &cut);
    if (!cut) return next;
    items = std::move(next);
  }
  return items;
}

}  // namespace jp::render
