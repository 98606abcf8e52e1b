// The checker's rules for orders with shaped items (core/model/shape.h), re-derived from the plan
// and the order alone: each unit is the voxel model of its item's pose (a cuboid without a shape:
// ceil(size / voxel) voxels a side, fully occupied) at its position, voxels [p + i e, p + (i+1) e).
// No two units share a voxel's interior; a unit's support is the share of its lowest layer's
// voxels whose bottom face touches the floor or another unit's voxel top with positive area; at
// kCom its voxel centroid lies inside the convex hull (Boost.Geometry) of its contact voxels
// (each column's lowest voxel, resting as above), com_margin inside; a unit whose column lies
// above another's in the same footprint comes later in the sequence; the bin's cog is the
// mass-weighted mean of the voxel centroids. Shares no code with the planners.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/check/stability_check.h"

namespace jp {

// "" if placement `p` is a valid pose of its item (index in range, size = the pose's voxel box);
// otherwise the problem in words. `p.item` must be valid.
std::string VoxelPoseProblem(const Instance& instance, const Placement& p);

// Overlap, support, com, sequence and cog of bin `bin` (placements with valid items and poses).
void CheckVoxelBin(const Instance& instance, const std::vector<double>& masses, std::size_t bin,
                   const PackedBin& packed, const CheckTolerances& tolerances, ViolationSink& out);

// The volume lower bound's count for item `item`: the fewest voxels of any of its poses times the
// voxel's volume, or 0 when no pose can stand alone in an empty bin (fits, weight, com).
Volume VoxelPackableVolume(const Instance& instance, const std::vector<double>& masses, int item);

}  // namespace jp
