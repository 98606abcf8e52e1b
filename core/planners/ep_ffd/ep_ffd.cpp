// EP-FFD (Crainic, Perboli, Tadei 2008): extreme points obtained by projecting the corners of each
// placed item along the axes onto the nearest item or wall; first fit over bins in opening order,
// points in (z, y, x) order; a placement is feasible when it stays in the bin and overlaps no item.
// Each point keeps its residual space (the free run along +x, +y, +z up to the first item or
// wall, as Crainic et al. maintain it): a necessary condition that rejects most candidates
// before the collision test.
#include <algorithm>
#include <array>
#include <optional>

#include "core/planners/ep_ffd/ep_ffd_policy.h"
#include "core/planners/first_fit.h"
#include "core/planners/planner.h"

namespace jp {

namespace {

using ExtremePoint = EpFfdPolicy::ExtremePoint;

bool PointBefore(const Point& a, const Point& b) {
  if (a.z != b.z) return a.z < b.z;
  if (a.y != b.y) return a.y < b.y;
  return a.x < b.x;
}

// Shrinks `room` of a point at `p` by item `b` in the three ray directions.
void ClipRoom(const Point& p, const Box& b, Dims& room) {
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    if (b.lo[a1] <= p[a1] && p[a1] < b.hi[a1] && b.lo[a2] <= p[a2] && p[a2] < b.hi[a2] &&
        b.hi[axis] > p[axis]) {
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

void AddExtremePoints(EpFfdPolicy::Bin& bin, const Box& k, const Dims& W) {
  for (ExtremePoint& e : bin.points) ClipRoom(e.at, k, e.room);
  const std::vector<Box>& boxes = bin.contents.reservations();
  const Point corners[3] = {
      {k.hi.x, k.lo.y, k.lo.z}, {k.lo.x, k.hi.y, k.lo.z}, {k.lo.x, k.lo.y, k.hi.z}};
  // Corner c (moved along axis c) is projected along the two other axes.
  for (int c = 0; c < 3; ++c) {
    for (int axis = 0; axis < 3; ++axis) {
      if (axis == c) continue;
      Point p = Project(corners[c], axis, boxes);
      auto pos = std::lower_bound(
          bin.points.begin(), bin.points.end(), p,
          [](const ExtremePoint& e, const Point& q) { return PointBefore(e.at, q); });
      if (pos != bin.points.end() && pos->at == p) continue;
      Dims room{W[0] - p.x, W[1] - p.y, W[2] - p.z};
      for (const Box& b : boxes) ClipRoom(p, b, room);
      bin.points.insert(pos, {p, room});
    }
  }
}

// Points whose residual space is smaller than every remaining unit (this includes points now
// covered by an item, whose room is zero) can never be used again.
void PrunePoints(std::vector<ExtremePoint>& points, Length min_edge, Volume min_volume) {
  std::erase_if(points, [&](const ExtremePoint& e) {
    return e.room[0] < min_edge || e.room[1] < min_edge || e.room[2] < min_edge ||
           VolumeOf(e.room) < min_volume;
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

std::optional<PlacementCandidate> EpFfdPolicy::FirstFit(const Bin& bin,
                                                        const std::vector<Dims>& orientations,
                                                        int item, double weight,
                                                        int bin_index) const {
  if (bin.contents.weight() + weight > bin_.max_weight) return std::nullopt;
  // Per orientation: the reservation's extents and the real box's offset in it.
  std::array<Dims, 6> reserved{};
  std::array<Point, 6> offset{};
  for (std::size_t k = 0; k < orientations.size() && k < 6; ++k) {
    reserved[k] = buffer_ > 0 ? ReservedSize(orientations[k], buffer_) : orientations[k];
    offset[k] = buffer_ > 0 ? ReservationOffset(orientations[k], buffer_) : Point{0, 0, 0};
  }
  for (const ExtremePoint& e : bin.points) {
    const Point& p = e.at;
    for (std::size_t k = 0; k < orientations.size(); ++k) {
      const Dims& d = orientations[k];
      const Dims& r = reserved[k];
      if (r[0] > e.room[0] || r[1] > e.room[1] || r[2] > e.room[2]) continue;
      if (bin.contents.Collides(BoxAt(p, r))) continue;
      const Point at{p.x + offset[k].x, p.y + offset[k].y, p.z};
      const Box placed = BoxAt(at, d);
      const double support = bin.contents.SupportFraction(placed);
      if (support < min_support_) continue;
      if (stability_ && !bin.stability.Admits(placed, item)) continue;
      if (accept_ && !(*accept_)(bin_index, placed, bin.contents.boxes())) continue;
      return PlacementCandidate{at, d, support};
    }
  }
  return std::nullopt;
}

void EpFfdPolicy::Place(Bin& bin, const Box& placed, int item, double weight) const {
  const Box reservation = buffer_ > 0 ? ReservationOf(placed, buffer_) : placed;
  bin.contents.Add(placed, weight, reservation);
  if (stability_) bin.stability.Add(placed, item);
  bin.free_volume -= VolumeOf(reservation);
  AddExtremePoints(bin, reservation, bin_.size);
}

void EpFfdPolicy::Prune(Bin& bin, Length min_edge, Volume min_volume) const {
  PrunePoints(bin.points, min_edge, min_volume);
}

Result<std::vector<PackedBin>> PackEpFfd(const Instance& instance, const std::vector<Unit>& given,
                                         const StabilityContext& stability, RunControl& control,
                                         const EpFfdParams&) {
  std::vector<Unit> units = given;
  if (instance.options().sort_items) {
    SortByVolumeThenHeight(instance, units);
    KeepPickClassOrder(instance, units);
  }
  const EpFfdPolicy policy(instance.bin(), instance.options().min_support, &stability,
                           instance.options().buffer, &control.params().accept_placement);
  control.CountCandidate();
  Result<std::vector<PackedBin>> bins = FirstFitPass(instance, units, policy, &control);
  if (bins.ok()) control.Offer(*bins);
  return bins;
}

}  // namespace jp
