#include "core/planners/heightmap/shaped.h"

#include <algorithm>
#include <tuple>

#include "core/planners/heightmap/two_passes.h"
#include "core/run_control.h"
#include "core/shape/voxelize.h"
#include "core/stability/contact_hull.h"

namespace jp {

PoseProfile ProfileOf(const ShapePose& pose, int index, Length voxel) {
  PoseProfile p;
  p.pose = index;
  const int nx = pose.cells[0], ny = pose.cells[1];
  p.bottom = HeightMatrix::Constant(nx, ny, kEmptyColumnBottom);
  p.top = HeightMatrix::Constant(nx, ny, kEmptyColumnTop);
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) {
      const int c = pose.Column(x, y);
      if (pose.bottom[c] < 0) continue;
      p.bottom(x, y) = pose.bottom[c] * voxel;
      p.top(x, y) = (pose.top[c] + 1) * voxel;
      if (pose.bottom[c] == 0) p.base.push_back({x, y});
    }
  }
  p.height = pose.cells[2] * voxel;
  const std::array<double, 3> c = VoxelCentroid(pose);
  for (int a = 0; a < 3; ++a) p.centroid[a] = c[a] * static_cast<double>(voxel);
  return p;
}

std::optional<ShapedBin> NewShapedBin(const Dims& bin, Length voxel) {
  ShapedBin out{HeightGrid(bin, voxel), 0};
  if (out.grid.resolution() != voxel) return std::nullopt;  // coarsened: columns would not align
  return out;
}

namespace {

struct Candidate {
  double score;
  Point at;
  int profile;
  double support;
  auto Key() const { return std::tuple(score, at.z, at.y, at.x, profile); }
};

// kCom for a shaped unit: its own centre of mass inside the convex hull of its contact voxels
// (each column's lowest voxel that rests on the floor or on a top at exactly its height).
bool ComInsideContacts(const HeightMatrix& heights, const PoseProfile& p, int x, int y, Length z,
                       Length voxel, const Point& at, Length margin) {
  std::vector<load_path::Contact> contacts;
  const double e = static_cast<double>(voxel);
  for (int i = 0; i < p.bottom.rows(); ++i) {
    for (int j = 0; j < p.bottom.cols(); ++j) {
      const Length foot = p.bottom(i, j);
      if (foot == kEmptyColumnBottom || heights(x + i, y + j) != z + foot) continue;
      const double lx = static_cast<double>(at.x + i * voxel);
      const double ly = static_cast<double>(at.y + j * voxel);
      contacts.push_back({lx, ly, lx + e, ly + e, e * e, -1});
    }
  }
  if (contacts.empty()) return false;
  const load_path::ContactHull hull(contacts);
  const double m = hull.Margin(static_cast<double>(at.x) + p.centroid[0],
                               static_cast<double>(at.y) + p.centroid[1]);
  return m >= static_cast<double>(margin);
}

}  // namespace

std::optional<ShapedCandidate> PackOneShaped(const ShapedBin& bin,
                                             std::span<const PoseProfile> profiles, double weight,
                                             const ShapedRules& rules) {
  if (bin.weight + weight > rules.max_weight) return std::nullopt;
  const HeightGrid& grid = bin.grid;
  const HeightMatrix& heights = grid.heights();
  const Length voxel = grid.resolution();
  const Length before_sum = heights.sum();
  std::vector<Candidate> candidates;
  for (std::size_t o = 0; o < profiles.size(); ++o) {
    const PoseProfile& p = profiles[o];
    const int w = static_cast<int>(p.bottom.rows()), h = static_cast<int>(p.bottom.cols());
    const int nx = grid.Positions(0, w * voxel), ny = grid.Positions(1, h * voxel);
    if (nx == 0 || ny == 0 || p.height > grid.bin()[2] || p.base.empty()) continue;
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        const Length z = ShapedLowestZ(heights, p, i, j);  // >= 0: a base column has H_b = 0
        if (z + p.height > grid.bin()[2]) continue;
        std::size_t supported = 0;
        for (const auto& [bi, bj] : p.base) supported += heights(i + bi, j + bj) == z;
        const double support = static_cast<double>(supported) / static_cast<double>(p.base.size());
        if (support < rules.min_support) continue;
        // Eq. B-2's sum without building H'_c: only the columns the pose raises change.
        Length after = before_sum;
        const auto block = heights.block(i, j, w, h);
        after += ((p.top.array() + z).max(block.array()) - block.array()).sum();
        const double score = rules.weights.c * (i + j) +
                             static_cast<double>(after) / static_cast<double>(voxel) -
                             rules.weights.beta * support;
        candidates.push_back({score, {i * voxel, j * voxel, z}, static_cast<int>(o), support});
      }
    }
  }
  const std::size_t checked =
      std::min(candidates.size(), static_cast<std::size_t>(std::max(rules.candidates, 1)));
  std::partial_sort(candidates.begin(), candidates.begin() + checked, candidates.end(),
                    [](const Candidate& a, const Candidate& b) { return a.Key() < b.Key(); });
  for (std::size_t k = 0; k < checked; ++k) {
    const Candidate& c = candidates[k];
    if (rules.level != StabilityLevel::kSupport &&
        !ComInsideContacts(heights, profiles[c.profile], static_cast<int>(c.at.x / voxel),
                           static_cast<int>(c.at.y / voxel), c.at.z, voxel, c.at,
                           rules.com_margin)) {
      continue;
    }
    return ShapedCandidate{c.at, c.profile, c.support};
  }
  return std::nullopt;
}

void PlaceShaped(ShapedBin& bin, const PoseProfile& profile, const Point& at, double weight) {
  const Length voxel = bin.grid.resolution();
  bin.grid.Raise(profile.top, static_cast<int>(at.x / voxel), static_cast<int>(at.y / voxel), at.z);
  bin.weight += weight;
}

Length OrderVoxel(const Instance& instance) {
  for (const ItemType& item : instance.items()) {
    if (item.shape) return item.shape->voxel;
  }
  return 0;
}

namespace {

std::shared_ptr<const Shape> ShapeOf(const Instance& instance, int item) {
  const ItemType& it = instance.items()[item];
  if (it.shape) return it.shape;
  return std::make_shared<const Shape>(BoxShape(
      it.size, it.rotation, std::max<Length>(OrderVoxel(instance), 1), it.allowed_vertical));
}

}  // namespace

Volume ShapedVolume(const Instance& instance, int item) {
  const std::shared_ptr<const Shape> shape = ShapeOf(instance, item);
  std::int64_t fewest = shape->poses.front().voxels;
  for (const ShapePose& p : shape->poses) fewest = std::min(fewest, p.voxels);
  const Volume e = shape->voxel;
  return e * e * e * fewest;
}

std::vector<std::shared_ptr<const Shape>> OrderShapes(const Instance& instance) {
  const Length voxel = OrderVoxel(instance);
  std::vector<std::shared_ptr<const Shape>> out;
  for (const ItemType& item : instance.items()) {
    out.push_back(item.shape ? item.shape
                             : std::make_shared<const Shape>(BoxShape(item.size, item.rotation,
                                                                      std::max<Length>(voxel, 1),
                                                                      item.allowed_vertical)));
  }
  return out;
}

std::vector<std::vector<PoseProfile>> ShapedPoseSets(const Shape& shape, bool cuboid,
                                                     Length voxel) {
  std::vector<PoseProfile> first, all;
  for (std::size_t k = 0; k < shape.poses.size(); ++k) {
    const ShapePose& pose = shape.poses[k];
    all.push_back(ProfileOf(pose, static_cast<int>(k), voxel));
    // A cuboid's first set keeps its given height (BoxShape's pose 0 is the given one); a
    // shape's, the poses on stable hull faces.
    const bool in_first = cuboid ? pose.cells[2] == shape.poses[0].cells[2] : pose.probability > 0;
    if (in_first) first.push_back(all.back());
  }
  std::vector<std::vector<PoseProfile>> sets;
  if (!first.empty()) sets.push_back(std::move(first));
  if (sets.empty() || sets.front().size() < all.size()) sets.push_back(std::move(all));
  return sets;
}

namespace {

ShapedRules RulesOf(const Instance& instance, const HeightmapParams& params) {
  const PackingOptions& o = instance.options();
  return {{params.c, params.beta},   params.candidates, o.min_support,
          instance.bin().max_weight, o.stability.level, o.stability.com_margin};
}

}  // namespace

std::string ShapedUnplaceableAlone(const Instance& instance, int item) {
  const Length voxel = OrderVoxel(instance);
  std::optional<ShapedBin> bin = NewShapedBin(instance.bin().size, voxel);
  if (!bin) return "the bin has too many voxel columns for this voxel_mm";
  const ItemType& it = instance.items()[item];
  const std::shared_ptr<const Shape> shape = ShapeOf(instance, item);
  for (const auto& set : ShapedPoseSets(*shape, it.shape == nullptr, voxel)) {
    if (PackOneShaped(*bin, set, it.weight, RulesOf(instance, {}))) return "";
  }
  return "no pose of its voxel model fits an empty bin under the order's stability rules";
}

Result<std::vector<PackedBin>> PackShapedHeightmap(const Instance& instance,
                                                   const std::vector<Unit>& given,
                                                   RunControl& control,
                                                   const HeightmapParams& params) {
  const Length voxel = OrderVoxel(instance);
  if (voxel < 1 || !NewShapedBin(instance.bin().size, voxel)) {
    return Status::InvalidArgument("voxel_mm gives the bin more than " +
                                   std::to_string(kMaxHeightmapCells) + " cells a side");
  }
  std::vector<Unit> rest = given;
  if (instance.options().sort_items) {
    SortByBaseAreaThenHeight(instance, rest);  // no pick classes here (Optimize refuses them)
  }
  const ShapedRules rules = RulesOf(instance, params);
  const std::vector<std::shared_ptr<const Shape>> shapes = OrderShapes(instance);
  std::vector<std::vector<std::vector<PoseProfile>>> sets;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    sets.push_back(ShapedPoseSets(*shapes[i], instance.items()[i].shape == nullptr, voxel));
  }
  return PackOneBinAtATime(
      instance, std::move(rest), control, [&] { return *NewShapedBin(instance.bin().size, voxel); },
      [&](ShapedBin& bin, const Unit& u, bool first) -> std::optional<Placement> {
        const ItemType& item = instance.items()[u.item];
        const auto& all = sets[u.item];  // the resting poses first, then every pose
        const std::vector<PoseProfile>& set = first ? all.front() : all.back();
        auto c = PackOneShaped(bin, set, item.weight, rules);
        if (!c) return std::nullopt;
        const PoseProfile& p = set[c->profile];
        PlaceShaped(bin, p, c->at, item.weight);
        const Dims size = shapes[u.item]->poses[p.pose].Extent(voxel);
        Placement placement{u.item, u.unit, c->at, size, 0, c->support};
        placement.pose = p.pose;
        return placement;
      });
}

}  // namespace jp
