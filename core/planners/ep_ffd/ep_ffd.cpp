// EP-FFD (Crainic, Perboli, Tadei 2008): extreme points obtained by projecting the corners of each
// placed item along the axes onto the nearest item or wall; first fit over bins in opening order,
// points in (z, y, x) order; a placement is feasible when it stays in the bin and overlaps no item.
// Each point keeps its residual space (the free run along +x, +y, +z up to the first item or
// wall, as Crainic et al. maintain it): a necessary condition that rejects most candidates
// before the collision test.
#include <algorithm>
#include <optional>

#include "core/space/bin_contents.h"
#include "core/planners/planner.h"
#include "core/space/remaining_units.h"

namespace jp {

namespace {

bool PointBefore(const Point& a, const Point& b) {
  if (a.z != b.z) return a.z < b.z;
  if (a.y != b.y) return a.y < b.y;
  return a.x < b.x;
}

struct ExtremePoint {
  Point at;
  Dims room;  // residual space along +x, +y, +z
};

struct OpenBin {
  int index;
  BinContents contents;
  std::vector<ExtremePoint> points;  // sorted by PointBefore of `at`, unique
  Volume free_volume;
};

// Shrinks `room` of a point at `p` by item `b` in the three ray directions.
void ClipRoom(const Point& p, const Box& b, Dims& room) {
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    if (b.lo[a1] <= p[a1] && p[a1] < b.hi[a1] && b.lo[a2] <= p[a2] && p[a2] < b.hi[a2] && b.hi[axis] > p[axis]) {
      room[axis] = std::min(room[axis], std::max<Length>(0, b.lo[axis] - p[axis]));
    }
  }
}

// Moves `p` along -axis until it meets the face of an item (or the wall at 0).
Point Project(const Point& p, int axis, const std::vector<Box>& boxes) {
  Length best = 0;
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  for (const Box& b : boxes) {
    const Length top = b.hi[axis];
    if (top > p[axis] || top <= best) continue;
    if (b.lo[a1] <= p[a1] && p[a1] < b.hi[a1] && b.lo[a2] <= p[a2] && p[a2] < b.hi[a2]) best = top;
  }
  Point q = p;
  (axis == 0 ? q.x : axis == 1 ? q.y : q.z) = best;
  return q;
}

void AddExtremePoints(OpenBin& bin, const Box& k, const Dims& W) {
  for (ExtremePoint& e : bin.points) ClipRoom(e.at, k, e.room);
  const std::vector<Box>& boxes = bin.contents.boxes();
  const Point corners[3] = {{k.hi.x, k.lo.y, k.lo.z}, {k.lo.x, k.hi.y, k.lo.z}, {k.lo.x, k.lo.y, k.hi.z}};
  // Corner c (moved along axis c) is projected along the two other axes.
  for (int c = 0; c < 3; ++c) {
    for (int axis = 0; axis < 3; ++axis) {
      if (axis == c) continue;
      Point p = Project(corners[c], axis, boxes);
      auto pos = std::lower_bound(bin.points.begin(), bin.points.end(), p,
                                  [](const ExtremePoint& e, const Point& q) { return PointBefore(e.at, q); });
      if (pos != bin.points.end() && pos->at == p) continue;
      Dims room{W[0] - p.x, W[1] - p.y, W[2] - p.z};
      for (const Box& b : boxes) ClipRoom(p, b, room);
      bin.points.insert(pos, {p, room});
    }
  }
}

std::optional<PlacementCandidate> FirstFit(const OpenBin& bin, const std::vector<Dims>& orientations,
                                  double weight, const Instance& instance) {
  if (bin.contents.weight() + weight > instance.bin().max_weight) return std::nullopt;
  for (const ExtremePoint& e : bin.points) {
    const Point& p = e.at;
    for (const Dims& d : orientations) {
      if (d[0] > e.room[0] || d[1] > e.room[1] || d[2] > e.room[2]) continue;
      const Box placed = BoxAt(p, d);
      if (bin.contents.Collides(placed)) continue;
      const double support = bin.contents.SupportFraction(placed);
      if (support < instance.options().min_support) continue;
      return PlacementCandidate{p, d, support};
    }
  }
  return std::nullopt;
}

// Points whose residual space is smaller than every remaining unit (this includes points now
// covered by an item, whose room is zero) can never be used again.
void PrunePoints(std::vector<ExtremePoint>& points, Length min_edge, Volume min_volume) {
  std::erase_if(points, [&](const ExtremePoint& e) {
    return e.room[0] < min_edge || e.room[1] < min_edge || e.room[2] < min_edge || VolumeOf(e.room) < min_volume;
  });
}

// FFD order of Crainic et al.: non-increasing volume, ties by non-increasing height.
void SortByVolumeThenHeight(const Instance& instance, std::vector<Unit>& units) {
  const auto& items = instance.items();
  std::stable_sort(units.begin(), units.end(), [&](const Unit& a, const Unit& b) {
    const Dims& da = items[a.item].size;
    const Dims& db = items[b.item].size;
    if (VolumeOf(da) != VolumeOf(db)) return VolumeOf(da) > VolumeOf(db);
    return da[2] > db[2];
  });
}

}  // namespace

Result<std::vector<PackedBin>> PackEpFfd(const Instance& instance, const std::vector<Unit>& given,
                                         RunControl& control) {
  std::vector<Unit> units = given;
  if (instance.options().sort_items) SortByVolumeThenHeight(instance, units);
  const RemainingUnits remaining(instance, units);
  const Dims& W = instance.bin().size;

  std::vector<PackedBin> result;
  std::vector<OpenBin> open;
  Length pruned_edge = 0;
  Volume pruned_volume = 0;
  for (std::size_t k = 0; k < units.size(); ++k) {
    const Unit& u = units[k];
    const ItemType& item = instance.items()[u.item];
    const std::vector<Dims> orientations = AllowedOrientations(item.size, item.rotation);
    const Volume volume = VolumeOf(item.size);

    std::optional<PlacementCandidate> fit;
    OpenBin* target = nullptr;
    for (OpenBin& bin : open) {
      if (bin.free_volume < volume) continue;
      fit = FirstFit(bin, orientations, item.weight, instance);
      if (fit) {
        target = &bin;
        break;
      }
    }
    if (!target) {
      result.emplace_back();
      open.push_back({static_cast<int>(result.size()) - 1, {}, {{Point{0, 0, 0}, W}}, VolumeOf(W)});
      target = &open.back();
      fit = FirstFit(*target, orientations, item.weight, instance);
      if (!fit) return Status::Internal("unit of sku '" + item.sku + "' does not fit an empty bin");
    }

    const Box placed = BoxAt(fit->at, fit->size);
    target->contents.Add(placed, item.weight);
    target->free_volume -= VolumeOf(fit->size);
    AddExtremePoints(*target, placed, W);
    const Length min_edge = remaining.min_edge(k + 1);
    const Volume min_volume = remaining.min_volume(k + 1);
    PrunePoints(target->points, min_edge, min_volume);
    if (min_edge > pruned_edge || min_volume > 2 * pruned_volume) {
      for (OpenBin& bin : open) PrunePoints(bin.points, min_edge, min_volume);
      pruned_edge = min_edge;
      pruned_volume = min_volume;
    }
    result[target->index].placements.push_back({u.item, u.unit, fit->at, fit->size, 0, fit->support});

    std::erase_if(open, [&](const OpenBin& b) { return b.points.empty() || b.free_volume < min_volume; });

    if (Status s = control.Tick(static_cast<std::int64_t>(k + 1)); !s.ok()) return s;
  }
  return result;
}

}  // namespace jp
