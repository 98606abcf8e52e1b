#include "core/space/bin_contents.h"

namespace jp {

void BinContents::Add(const Box& box, double weight, const Box& reservation) {
  by_top_[box.hi.z].push_back(static_cast<int>(boxes_.size()));
  if (!reserved_ && !(reservation == box)) {
    reservations_ = boxes_;  // the boxes so far are their own reservations
    reserved_ = true;
  }
  boxes_.push_back(box);
  if (reserved_) reservations_.push_back(reservation);
  weight_ += weight;
}

double BinContents::SupportFraction(const Box& c) const {
  const Area base = (c.hi.x - c.lo.x) * (c.hi.y - c.lo.y);
  if (c.lo.z == 0) {
    if (!deck_) return 1.0;
    return static_cast<double>(FootprintOverlap(c, *deck_)) / static_cast<double>(base);
  }
  auto it = by_top_.find(c.lo.z);
  if (it == by_top_.end()) return 0.0;
  // Boxes ending at the same height cannot overlap each other in xy (they would overlap in 3D
  // just below that height), so the overlaps add up exactly.
  Area supported = 0;
  for (int i : it->second) supported += FootprintOverlap(boxes_[i], c);
  return static_cast<double>(supported) / static_cast<double>(base);
}

bool BinContents::Collides(const Box& c) const {
  for (const Box& b : reservations()) {
    if (Overlaps(b, c)) return true;
  }
  return false;
}

}  // namespace jp
