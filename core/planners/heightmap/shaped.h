// Heightmap minimization for orders with irregular items (thesis 002, Appendix B-1, Eq. 3-6/3-7):
// every item is a voxel model (core/model/shape.h; a cuboid without a shape becomes a box of
// whole voxels), the heightmap's cells are the voxels' columns (resolution = the voxel edge), Z
// is Eq. B-1 with the pose's bottom profile and the heightmap rises by its top profile (Eq. B-2).
// Support is the share of the pose's base voxels (its lowest layer) that rest on the floor or on
// a top at exactly their height (Eq. 3-6); at kCom the unit's own centre of mass must lie inside
// the convex hull of its contact voxels (each column's lowest voxel resting on the floor or on a
// top at its height), com_margin inside; loads from units above are not part of it. Voxel columns
// are exact integer boxes, so nothing placed overlaps, and the planner never builds under an
// overhang.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "core/model/instance.h"
#include "core/model/shape.h"
#include "core/model/solution.h"
#include "core/optimize.h"
#include "core/planners/heightmap/height_grid.h"
#include "core/planners/heightmap/score.h"
#include "core/planners/planner.h"

namespace jp {

class RunControl;

// A column the pose leaves empty: its bottom is out of reach (Eq. B-1 ignores it) and its top
// never raises the heightmap (Eq. B-2).
inline constexpr Length kEmptyColumnBottom = kMaxTicks * 4;
inline constexpr Length kEmptyColumnTop = -kMaxTicks * 4;

// A pose as the heightmap sees it, in ticks from the pose's grid corner.
struct PoseProfile {
  int pose = 0;              // index into the shape's poses
  HeightMatrix bottom, top;  // H_b (the bottom of the lowest voxel) and H_t (top of highest)
  Length height = 0;         // the voxel grid's z extent
  std::vector<std::array<int, 2>> base;  // the columns with a voxel in the lowest layer
  std::array<double, 3> centroid{};      // of the occupied voxels, ticks
};
PoseProfile ProfileOf(const ShapePose& pose, int index, Length voxel);

// Eq. B-1 for a shaped pose set at cell (x, y): max over its occupied columns of H_c - H_b.
inline Length ShapedLowestZ(const HeightMatrix& container, const PoseProfile& p, int x, int y) {
  return LowestCollisionFreeZ(container, p.bottom, x, y);
}

struct ShapedRules {
  HeightmapWeights weights;
  int candidates = 100;
  double min_support = 0;
  double max_weight = 0;
  StabilityLevel level = StabilityLevel::kSupport;
  Length com_margin = 0;
};

struct ShapedCandidate {
  Point at;
  int profile = 0;  // index into the profiles given
  double support = 0;
};

struct ShapedBin {
  HeightGrid grid;
  double weight = 0;
};
// Fails (nullopt) when the voxel edge would give the bin more than kMaxHeightmapCells cells.
std::optional<ShapedBin> NewShapedBin(const Dims& bin, Length voxel);

// packOneItem on voxels: the best-scored candidate that passes support (and com).
std::optional<ShapedCandidate> PackOneShaped(const ShapedBin& bin,
                                             std::span<const PoseProfile> profiles, double weight,
                                             const ShapedRules& rules);
void PlaceShaped(ShapedBin& bin, const PoseProfile& profile, const Point& at, double weight);

// The voxel model every item of an order with shapes is planned with (BoxShape for cuboids).
std::vector<std::shared_ptr<const Shape>> OrderShapes(const Instance& instance);
// The fewest voxels of any pose of the item's model, as a volume (ticks^3): what the volume
// lower bound counts (poses of a rotated solid differ by a few voxels).
Volume ShapedVolume(const Instance& instance, int item);
// The order's one voxel edge (0 without shapes).
Length OrderVoxel(const Instance& instance);

// Algorithm 6's sets per item: the resting poses (and a cuboid's upright ones), then every pose.
std::vector<std::vector<PoseProfile>> ShapedPoseSets(const Shape& shape, bool cuboid, Length voxel);

// The heightmap planner for an order with shapes (PackHeightmap calls it); one bin at a time.
Result<std::vector<PackedBin>> PackShapedHeightmap(const Instance& instance,
                                                   const std::vector<Unit>& units,
                                                   RunControl& control,
                                                   const HeightmapParams& params);
// Whether one unit of `item` can stand in an empty bin under the order's rules ("" if so).
std::string ShapedUnplaceableAlone(const Instance& instance, int item);

}  // namespace jp
