// An irregular item as voxels (thesis 002, §3-1-4): per allowed pose the rotation that turns the
// item into it, the voxel grid's extent and occupancy, and per (x, y) column the lowest and
// highest occupied voxel (the bottom and top profiles of Appendix B-1). Plain data; built by
// core/shape/ (voxelize.h). Voxels are cubes of `voxel` ticks, so a pose set at a position in
// ticks occupies exact integer boxes: overlap tests never round.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/model/geometry.h"

namespace jp {

struct ShapePose {
  // Row-major 3x3 rotation from the item's given frame to the bin's (about its centroid).
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<int, 3> cells{0, 0, 0};  // voxels along x, y, z
  // Per column c = x + cells[0] * y: lowest and highest occupied voxel index, -1 if empty.
  std::vector<std::int32_t> bottom, top;
  std::vector<std::uint8_t> occupied;  // x + cells[0] * (y + cells[1] * z): 1 if inside
  std::int64_t voxels = 0;             // occupied count
  // Appendix B-2: the chance that the item, dropped at random, comes to rest on this pose's
  // hull face (shared by its yaw turns); 0 for the PCA fallback pose when no face is stable.
  double probability = 0;

  int Column(int x, int y) const { return x + cells[0] * y; }
  bool Occupied(int x, int y, int z) const {
    return occupied[static_cast<std::size_t>(x) + cells[0] * (y + std::size_t{1} * cells[1] * z)];
  }
  // The voxel model's bounding box in ticks for a voxel edge of `voxel` ticks.
  Dims Extent(Length voxel) const { return {cells[0] * voxel, cells[1] * voxel, cells[2] * voxel}; }
};

struct Shape {
  std::string kind;              // "cylinder", "sphere", "l-block", "torus", "mesh": for reports
  Length voxel = 1;              // voxel edge, ticks
  std::vector<ShapePose> poses;  // most probable first; never empty in a built Shape
};

// Documented bounds (core/shape/voxelize.h enforces them, the api reports them).
inline constexpr int kMaxShapeCellsPerAxis = 128;        // voxels along any axis of a pose
inline constexpr std::int64_t kMaxShapeCells = 1 << 18;  // nx * ny * nz per pose
inline constexpr int kMaxRestingFaces = 4;               // most probable stable hull faces
inline constexpr int kYawSteps = 8;                      // Table 3-1: yaw in steps of pi/4
inline constexpr int kMaxShapedItemTypes = 64;           // item lines with a shape per order

}  // namespace jp
