// The heightmap of an open bin (thesis 002, Appendix B-1): an integer grid of top heights over
// square cells of `resolution` ticks; cell (i, j) covers x in [i r, (i+1) r), y in [j r, (j+1) r)
// (the last row and column may be cut by the wall). A cell holds the highest top of any box
// over any part of it, so a box set on the grid at Eq. B-1's Z never overlaps a placed box,
// whatever the resolution: geometry stays integer and exact, a coarse grid only wastes room.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/model/geometry.h"

namespace jp {

// Heights in ticks, indexed [x cell, y cell].
using HeightMatrix = Eigen::Matrix<Length, Eigen::Dynamic, Eigen::Dynamic>;

// Eq. B-1: Z = max_{i<w, j<h} (H_c[x+i, y+j] - H_b[i, j]), the lowest collision-free height of an
// item whose bottom-up heightmap H_b (w x h cells) is set at cell (x, y) of the container's H_c.
Length LowestCollisionFreeZ(const HeightMatrix& container, const HeightMatrix& bottom, int x,
                            int y);
// Eq. B-2: H'_c[x+i, y+j] = max(H_t[i, j] + Z, H_c[x+i, y+j]) for the item's top-down H_t.
void RaiseHeightmap(HeightMatrix& container, const HeightMatrix& top, int x, int y, Length z);

// A grid finer than this many cells along the bin's longer side is coarsened (AutoResolution
// and HeightGrid: it bounds the memory and the search, cells^2 positions per orientation).
inline constexpr int kMaxHeightmapCells = 400;
// The automatic resolution aims at no more than this many cells along the longer side.
inline constexpr int kAutoHeightmapCells = 100;

// The gcd of the bin's x, y and every item extent (so every placement is flush and no room is
// lost), or, when that gives more than kAutoHeightmapCells cells along the longer side, the
// smallest resolution that gives at most that many.
Length AutoResolution(const Dims& bin, const std::vector<Dims>& item_sizes);

class HeightGrid {
 public:
  // `resolution` > 0; raised when the bin would have more than kMaxHeightmapCells a side.
  HeightGrid(const Dims& bin, Length resolution);

  Length resolution() const { return resolution_; }
  const Dims& bin() const { return bin_; }
  const HeightMatrix& heights() const { return heights_; }
  int cells(int axis) const {
    return static_cast<int>(axis == 0 ? heights_.rows() : heights_.cols());
  }
  // Cells an extent covers from a cell boundary: ceil(extent / resolution).
  int CellsFor(Length extent) const {
    return static_cast<int>((extent + resolution_ - 1) / resolution_);
  }
  // Grid positions i (corner at i * resolution) where `extent` stays inside the bin along `axis`.
  int Positions(int axis, Length extent) const {
    return extent > bin_[axis] ? 0 : static_cast<int>((bin_[axis] - extent) / resolution_) + 1;
  }
  // Eq. B-1 for a cuboid (H_b = 0) covering w x h cells from cell (x, y).
  Length LowestZ(int x, int y, int w, int h) const;
  // Eq. B-2 for a placed cuboid: every cell its base touches rises to its top.
  void Add(const Box& box);
  // Eq. B-2 for a shaped pose whose top-down profile `top` (ticks above its grid's bottom) is
  // set at cell (x, y), height z.
  void Raise(const HeightMatrix& top, int x, int y, Length z) {
    RaiseHeightmap(heights_, top, x, y, z);
  }

 private:
  Dims bin_;
  Length resolution_;
  HeightMatrix heights_;
};

}  // namespace jp
