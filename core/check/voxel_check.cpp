#include "core/check/voxel_check.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>

namespace jp {

namespace {

namespace bg = boost::geometry;
using XY = bg::model::d2::point_xy<double>;
using Kind = PlanLocation::Kind;

constexpr double kSupportTolerance = 1e-9;
constexpr double kMinSupportSlack = 1e-12;

Length VoxelOf(const Instance& in) {
  for (const ItemType& it : in.items()) {
    if (it.shape) return it.shape->voxel;
  }
  return 1;
}

// Floor and ceiling of a / b for b > 0 and any sign of a.
Length FloorDiv(Length a, Length b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
Length CeilDiv(Length a, Length b) { return -FloorDiv(-a, b); }

// A placed unit: its voxel grid's corner and an occupancy test.
struct Solid {
  Point at;
  std::array<int, 3> cells{};
  const ShapePose* pose = nullptr;  // null: every voxel occupied (a cuboid)
  bool Occupied(int x, int y, int z) const {
    if (x < 0 || y < 0 || z < 0 || x >= cells[0] || y >= cells[1] || z >= cells[2]) return false;
    return pose == nullptr || pose->Occupied(x, y, z);
  }
};

std::optional<Solid> SolidOf(const Instance& in, const Placement& p) {
  const ItemType& it = in.items()[p.item];
  const Length e = VoxelOf(in);
  Solid s;
  s.at = p.position;
  if (it.shape) {
    if (p.pose < 0 || p.pose >= static_cast<int>(it.shape->poses.size())) return std::nullopt;
    s.pose = &it.shape->poses[p.pose];
    s.cells = s.pose->cells;
  } else {
    for (int a = 0; a < 3; ++a) s.cells[a] = static_cast<int>(p.size[a] / e);
  }
  return s;
}

// Voxel indices of `b` along one axis whose interval meets voxel `i` of `a` (at most two).
std::array<int, 2> Meeting(Length a_at, int i, Length b_at, Length e) {
  const Length lo = a_at + i * e - b_at;  // voxel i of a, in b's frame: [lo, lo + e)
  // b's voxel k spans [k e, (k+1) e): it meets when k e < lo + e and lo < (k+1) e, that is
  // floor(lo / e) <= k <= ceil(lo / e).
  return {static_cast<int>(FloorDiv(lo, e)), static_cast<int>(CeilDiv(lo, e))};
}

bool SolidsOverlap(const Solid& a, const Solid& b, Length e) {
  for (int z = 0; z < a.cells[2]; ++z) {
    const auto kz = Meeting(a.at.z, z, b.at.z, e);
    for (int y = 0; y < a.cells[1]; ++y) {
      const auto ky = Meeting(a.at.y, y, b.at.y, e);
      for (int x = 0; x < a.cells[0]; ++x) {
        if (!a.Occupied(x, y, z)) continue;
        const auto kx = Meeting(a.at.x, x, b.at.x, e);
        for (int bz = kz[0]; bz <= kz[1]; ++bz) {
          for (int by = ky[0]; by <= ky[1]; ++by) {
            for (int bx = kx[0]; bx <= kx[1]; ++bx) {
              if (b.Occupied(bx, by, bz)) return true;
            }
          }
        }
      }
    }
  }
  return false;
}

// The lowest occupied voxel of column (x, y), -1 if none.
int LowestIn(const Solid& s, int x, int y) {
  for (int z = 0; z < s.cells[2]; ++z) {
    if (s.Occupied(x, y, z)) return z;
  }
  return -1;
}
int HighestIn(const Solid& s, int x, int y) {
  for (int z = s.cells[2] - 1; z >= 0; --z) {
    if (s.Occupied(x, y, z)) return z;
  }
  return -1;
}

// Whether the voxel bottom face [x0, x0+e) x [y0, y0+e) at height h rests on the floor or on a
// voxel top of another solid.
bool Rests(const std::vector<Solid>& all, std::size_t self, Length x0, Length y0, Length h,
           Length e) {
  if (h == 0) return true;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (k == self) continue;
    const Solid& o = all[k];
    const Length rel_z = h - o.at.z;  // the top of o's voxel rel_z / e - 1
    if (rel_z <= 0 || rel_z % e != 0) continue;
    const int vz = static_cast<int>(rel_z / e) - 1;
    if (vz >= o.cells[2]) continue;
    const auto kx = Meeting(x0, 0, o.at.x, e);
    const auto ky = Meeting(y0, 0, o.at.y, e);
    for (int by = ky[0]; by <= ky[1]; ++by) {
      for (int bx = kx[0]; bx <= kx[1]; ++bx) {
        if (o.Occupied(bx, by, vz)) return true;
      }
    }
  }
  return false;
}

std::array<double, 3> Centroid(const Solid& s, Length e) {
  std::array<double, 3> sum{0, 0, 0};
  double n = 0;
  for (int z = 0; z < s.cells[2]; ++z) {
    for (int y = 0; y < s.cells[1]; ++y) {
      for (int x = 0; x < s.cells[0]; ++x) {
        if (!s.Occupied(x, y, z)) continue;
        sum[0] += x + 0.5;
        sum[1] += y + 0.5;
        sum[2] += z + 0.5;
        n += 1;
      }
    }
  }
  const double ed = static_cast<double>(e);
  return {static_cast<double>(s.at.x) + sum[0] / n * ed,
          static_cast<double>(s.at.y) + sum[1] / n * ed,
          static_cast<double>(s.at.z) + sum[2] / n * ed};
}

// Signed distance from (x, y) to the boundary of the hull of the squares, > 0 inside.
double HullMargin(const std::vector<std::array<Length, 2>>& squares, Length e, double x, double y) {
  bg::model::multi_point<XY> corners;
  for (const auto& [sx, sy] : squares) {
    for (int k = 0; k < 4; ++k) {
      bg::append(corners, XY(static_cast<double>(sx + (k & 1 ? e : 0)),
                             static_cast<double>(sy + (k & 2 ? e : 0))));
    }
  }
  bg::model::polygon<XY> hull;
  bg::convex_hull(corners, hull);
  bg::model::linestring<XY> ring(hull.outer().begin(), hull.outer().end());
  const double d = bg::distance(XY(x, y), ring);
  return bg::covered_by(XY(x, y), hull) ? d : -d;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::string VoxelPoseProblem(const Instance& in, const Placement& p) {
  const ItemType& it = in.items()[p.item];
  const Length e = VoxelOf(in);
  if (it.shape) {
    if (p.pose < 0 || p.pose >= static_cast<int>(it.shape->poses.size())) {
      return "has pose " + std::to_string(p.pose) + ", outside [0, " +
             std::to_string(it.shape->poses.size()) + ") of sku " + it.sku + "'s voxel model";
    }
    if (p.size != it.shape->poses[p.pose].Extent(e)) {
      return "has a size other than its pose's voxel bounding box";
    }
    return "";
  }
  // A cuboid in a voxel plan: an allowed orientation rounded up to whole voxels.
  for (const Dims& d : AllowedOrientations(it)) {
    const Dims rounded{CeilDiv(d[0], e) * e, CeilDiv(d[1], e) * e, CeilDiv(d[2], e) * e};
    if (p.size == rounded) return "";
  }
  return "has a size that is no allowed rotation of sku " + it.sku + " rounded up to voxels";
}

void CheckVoxelBin(const Instance& in, const std::vector<double>& masses, std::size_t bin,
                   const PackedBin& packed, const CheckTolerances& tolerances, ViolationSink& out) {
  const Length e = VoxelOf(in);
  const std::vector<Placement>& ps = packed.placements;
  const int n = static_cast<int>(ps.size());
  std::vector<Solid> solids;
  for (const Placement& p : ps) {
    std::optional<Solid> s = SolidOf(in, p);
    if (!s) return;  // reported by VoxelPoseProblem
    solids.push_back(*s);
  }
  auto at = [&](int k) { return PlanLocation{Kind::kPlacement, bin, static_cast<std::size_t>(k)}; };
  // Overlap and order, over pairs whose boxes meet (the boxes are the voxel grids).
  for (int i = 0; i < n && !out.full(); ++i) {
    for (int j = i + 1; j < n && !out.full(); ++j) {
      const Placement &a = ps[i], &b = ps[j];
      auto shared = [&](int axis) {
        return std::min(a.position[axis] + a.size[axis], b.position[axis] + b.size[axis]) -
               std::max(a.position[axis], b.position[axis]);
      };
      if (shared(0) <= 0 || shared(1) <= 0) continue;
      if (shared(2) > 0 && SolidsOverlap(solids[i], solids[j], e)) {
        out.Add({at(j), "overlaps (voxels)", at(i), ""});
        continue;
      }
      // Buildable from above: where a column of one lies over a column of the other, the lower
      // one comes first.
      const Solid &sa = solids[i], &sb = solids[j];
      bool a_below = false, b_below = false;
      for (int y = 0; y < sa.cells[1]; ++y) {
        const auto ky = Meeting(sa.at.y, y, sb.at.y, e);
        for (int x = 0; x < sa.cells[0]; ++x) {
          const int alo = LowestIn(sa, x, y);
          if (alo < 0) continue;
          const int ahi = HighestIn(sa, x, y);
          const auto kx = Meeting(sa.at.x, x, sb.at.x, e);
          for (int by = ky[0]; by <= ky[1]; ++by) {
            for (int bx = kx[0]; bx <= kx[1]; ++bx) {
              const int blo = LowestIn(sb, bx, by);
              if (blo < 0) continue;
              const int bhi = HighestIn(sb, bx, by);
              if (sa.at.z + (ahi + 1) * e <= sb.at.z + blo * e) a_below = true;
              if (sb.at.z + (bhi + 1) * e <= sa.at.z + alo * e) b_below = true;
            }
          }
        }
      }
      const int low = a_below ? i : j, high = a_below ? j : i;
      if ((a_below || b_below) && ((a_below && b_below) || ps[low].sequence >= ps[high].sequence)) {
        out.Add({at(high), "has sequence " + std::to_string(ps[high].sequence) + " but lies above",
                 at(low), ": not buildable from above"});
      }
    }
  }
  // Support (Eq. 3-6 on voxels) and com.
  const double min_support = in.options().min_support;
  const StabilityLevel level = in.options().stability.level;
  for (int i = 0; i < n && !out.full(); ++i) {
    const Solid& s = solids[i];
    int base = 0, rested = 0;
    std::vector<std::array<Length, 2>> contacts;
    for (int y = 0; y < s.cells[1]; ++y) {
      for (int x = 0; x < s.cells[0]; ++x) {
        const int low = LowestIn(s, x, y);
        if (low < 0) continue;
        const Length x0 = s.at.x + x * e, y0 = s.at.y + y * e, h = s.at.z + low * e;
        const bool rests = Rests(solids, i, x0, y0, h, e);
        if (low == 0) {
          ++base;
          rested += rests;
        }
        if (rests) contacts.push_back({x0, y0});
      }
    }
    const double support = base > 0 ? static_cast<double>(rested) / base : 0;
    if (!(std::fabs(ps[i].support - support) <= kSupportTolerance)) {
      out.Add({at(i),
               "declares support " + Num(ps[i].support) + " but rests on " + Num(support) +
                   " of its base voxels",
               std::nullopt, ""});
    }
    if (support < min_support - kMinSupportSlack) {
      out.Add({at(i),
               "rests on " + Num(support) + " of its base voxels, below min_support " +
                   Num(min_support),
               std::nullopt, ""});
    }
    if (level != StabilityLevel::kSupport) {
      const std::array<double, 3> c = Centroid(s, e);
      const double margin = contacts.empty() ? -INFINITY : HullMargin(contacts, e, c[0], c[1]);
      const double need = static_cast<double>(in.options().stability.com_margin) -
                          1e-9 * static_cast<double>(in.bin().size[0] + in.bin().size[1]);
      if (!(margin >= need)) {
        out.Add({at(i),
                 "has its centre of mass " + Num(margin) +
                     " ticks inside its voxel contacts' hull, below com_margin " +
                     std::to_string(in.options().stability.com_margin),
                 std::nullopt, ""});
      }
    }
  }
  // The bin's cog.
  double mass = 0;
  std::array<double, 3> moment{0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const std::array<double, 3> c = Centroid(solids[i], e);
    const double m = masses[ps[i].item];
    for (int a = 0; a < 3; ++a) moment[a] += m * c[a];
    mass += m;
  }
  const double slack =
      tolerances.length_ticks +
      1e-9 * static_cast<double>(std::max({in.bin().size[0], in.bin().size[1], in.bin().size[2]}));
  for (int a = 0; a < 3 && mass > 0; ++a) {
    if (std::isfinite(tolerances.length_ticks) &&
        !(std::fabs(packed.cog[a] - moment[a] / mass) <= slack)) {
      out.Add({PlanLocation{Kind::kBin, bin, 0},
               "declares cog " + Num(packed.cog[a]) + " on axis " + std::to_string(a) +
                   " but its voxels give " + Num(moment[a] / mass),
               std::nullopt, ""});
    }
  }
}

Volume VoxelPackableVolume(const Instance& in, const std::vector<double>&, int item) {
  const ItemType& it = in.items()[item];
  if (it.weight > in.bin().max_weight) return 0;
  const Length e = VoxelOf(in);
  const Dims& bin = in.bin().size;
  std::vector<Solid> poses;
  if (it.shape) {
    for (const ShapePose& p : it.shape->poses) poses.push_back({{0, 0, 0}, p.cells, &p});
  } else {
    for (const Dims& d : AllowedOrientations(it)) {
      poses.push_back({{0, 0, 0},
                       {static_cast<int>(CeilDiv(d[0], e)), static_cast<int>(CeilDiv(d[1], e)),
                        static_cast<int>(CeilDiv(d[2], e))},
                       nullptr});
    }
  }
  bool alone = false;
  std::int64_t fewest = -1;
  for (const Solid& s : poses) {
    std::int64_t voxels = 0;
    for (int z = 0; z < s.cells[2]; ++z) {
      for (int y = 0; y < s.cells[1]; ++y) {
        for (int x = 0; x < s.cells[0]; ++x) voxels += s.Occupied(x, y, z);
      }
    }
    fewest = fewest < 0 ? voxels : std::min(fewest, voxels);
    bool fits = true;
    for (int a = 0; a < 3; ++a) fits = fits && s.cells[a] * e <= bin[a];
    if (!fits || alone) continue;
    if (in.options().stability.level == StabilityLevel::kSupport) {
      alone = true;
      continue;
    }
    std::vector<std::array<Length, 2>> contacts;
    for (int y = 0; y < s.cells[1]; ++y) {
      for (int x = 0; x < s.cells[0]; ++x) {
        if (s.Occupied(x, y, 0)) contacts.push_back({x * e, y * e});
      }
    }
    const std::array<double, 3> c = Centroid(s, e);
    alone = !contacts.empty() && HullMargin(contacts, e, c[0], c[1]) >=
                                     static_cast<double>(in.options().stability.com_margin) -
                                         1e-9 * static_cast<double>(bin[0] + bin[1]);
  }
  if (!alone) return 0;
  return Volume{e} * e * e * fewest;
}

}  // namespace jp
