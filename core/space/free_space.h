// Jampack's free-space list: ICP-BCP pairs, i.e. maximal empty boxes of one bin, each given by
// its internal corner point (lo, back-left-bottom) and bounding corner point (hi).
// Algorithm 2 of Agarwal et al. (updateICP) plus removeDuplicateICP, which here also drops boxes
// contained in another, so the list holds only maximal boxes.
#pragma once

#include <vector>

#include "core/model/geometry.h"

namespace jp {

class FreeSpace {
 public:
  explicit FreeSpace(const Dims& bin);

  // Splits every free box the placed item overlaps by the item's six face planes, then removes
  // duplicates and boxes contained in others.
  void Place(const Box& item);

  // Drops boxes that cannot hold an item whose every edge is >= min_edge and whose volume is
  // >= min_volume (no remaining unit could use them).
  void Prune(Length min_edge, Volume min_volume);

  // Boxes ordered by their ICP: lowest z, then y, then x (the paper's priority); ties by larger
  // volume first, so the order is deterministic.
  const std::vector<Box>& boxes() const { return boxes_; }
  Volume max_volume() const { return max_volume_; }
  // Componentwise maxima of the boxes' extents sorted ascending: a unit whose sorted extents
  // exceed these fits no box in any orientation (a cheap necessary test).
  const Dims& max_sorted_extents() const { return max_sorted_; }

 private:
  void Recompute();
  std::vector<Box> boxes_;
  Volume max_volume_ = 0;
  Dims max_sorted_{};
};

}  // namespace jp
