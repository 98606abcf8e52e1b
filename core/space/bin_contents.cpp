#include "core/space/bin_contents.h"

#include <algorithm>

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

const std::vector<int>* BinContents::TopsAt(Length z) const {
  auto it = by_top_.find(z);
  return it == by_top_.end() ? nullptr : &it->second;
}

double BinContents::SupportFraction(const Box& c) const {
  const Area base = (c.hi.x - c.lo.x) * (c.hi.y - c.lo.y);
  if (c.lo.z == 0) {
    if (!deck_) return 1.0;
    return static_cast<double>(FootprintOverlap(c, *deck_)) / static_cast<double>(base);
  }
  const std::vector<int>* tops = TopsAt(c.lo.z);
  if (!tops) return 0.0;
  // Boxes ending at the same height cannot overlap each other in xy (they would overlap in 3D
  // just below that height), so the overlaps add up exactly.
  Area supported = 0;
  for (int i : *tops) supported += FootprintOverlap(boxes_[i], c);
  return static_cast<double>(supported) / static_cast<double>(base);
}

BinContents::Carried BinContents::CarriedPart(const Box& c) const {
  Carried out;
  auto add = [&](const Box& under) {
    const Area overlap = FootprintOverlap(under, c);  // adds up as in SupportFraction
    if (overlap <= 0) return;
    const Point lo{std::max(under.lo.x, c.lo.x), std::max(under.lo.y, c.lo.y), 0};
    const Point hi{std::min(under.hi.x, c.hi.x), std::min(under.hi.y, c.hi.y), 0};
    if (out.area == 0) {
      out.bounds = {lo, hi};
    } else {
      out.bounds.lo = {std::min(out.bounds.lo.x, lo.x), std::min(out.bounds.lo.y, lo.y), 0};
      out.bounds.hi = {std::max(out.bounds.hi.x, hi.x), std::max(out.bounds.hi.y, hi.y), 0};
    }
    out.area += overlap;
  };
  if (c.lo.z == 0) {
    add(deck_ ? *deck_ : c);
  } else if (const std::vector<int>* tops = TopsAt(c.lo.z)) {
    for (int i : *tops) add(boxes_[i]);
  }
  return out;
}

bool BinContents::Collides(const Box& c) const {
  for (const Box& b : reservations()) {
    if (Overlaps(b, c)) return true;
  }
  return false;
}

}  // namespace jp
