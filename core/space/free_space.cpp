#include "core/space/free_space.h"

#include <algorithm>
#include <tuple>

namespace jp {

namespace {

bool IcpBefore(const Box& a, const Box& b) {
  if (a.lo.z != b.lo.z) return a.lo.z < b.lo.z;
  if (a.lo.y != b.lo.y) return a.lo.y < b.lo.y;
  if (a.lo.x != b.lo.x) return a.lo.x < b.lo.x;
  const Volume va = VolumeOf(a), vb = VolumeOf(b);
  if (va != vb) return va > vb;
  return std::tie(a.hi.x, a.hi.y, a.hi.z) < std::tie(b.hi.x, b.hi.y, b.hi.z);
}

// Algorithm 2, lines 5-22: the parts of `c` on each side of the item's six planes.
void Split(const Box& c, const Box& o, std::vector<Box>& out) {
  if (o.lo.x > c.lo.x) out.push_back({c.lo, {o.lo.x, c.hi.y, c.hi.z}});  // back
  if (o.hi.x < c.hi.x) out.push_back({{o.hi.x, c.lo.y, c.lo.z}, c.hi});  // front
  if (o.lo.y > c.lo.y) out.push_back({c.lo, {c.hi.x, o.lo.y, c.hi.z}});  // left
  if (o.hi.y < c.hi.y) out.push_back({{c.lo.x, o.hi.y, c.lo.z}, c.hi});  // right
  if (o.lo.z > c.lo.z) out.push_back({c.lo, {c.hi.x, c.hi.y, o.lo.z}});  // bottom
  if (o.hi.z < c.hi.z) out.push_back({{c.lo.x, c.lo.y, o.hi.z}, c.hi});  // top
}

}  // namespace

FreeSpace::FreeSpace(const Dims& bin) {
  boxes_.push_back({{0, 0, 0}, {bin[0], bin[1], bin[2]}});
  Recompute();
}

void FreeSpace::Place(const Box& item) {
  std::vector<Box> kept, fresh;
  kept.reserve(boxes_.size());
  for (const Box& c : boxes_) {
    if (Overlaps(c, item)) {
      Split(c, item, fresh);
    } else {
      kept.push_back(c);
    }
  }
  // Maximality holds for `kept`; a fresh box lies inside a box that was maximal, so it can never
  // strictly contain a kept box: only fresh boxes need testing, against kept and other fresh.
  std::vector<Box> survivors;
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    const Box& f = fresh[i];
    bool redundant =
        std::any_of(kept.begin(), kept.end(), [&](const Box& k) { return Contains(k, f); });
    for (std::size_t j = 0; j < fresh.size() && !redundant; ++j) {
      if (j == i || !Contains(fresh[j], f)) continue;
      // Of two identical boxes keep the first.
      redundant = !(fresh[j] == f) || j < i;
    }
    if (!redundant) survivors.push_back(f);
  }
  std::sort(survivors.begin(), survivors.end(), IcpBefore);
  boxes_.clear();
  std::merge(kept.begin(), kept.end(), survivors.begin(), survivors.end(),
             std::back_inserter(boxes_), IcpBefore);
  Recompute();
}

void FreeSpace::Prune(Length min_edge, Volume min_volume) {
  std::erase_if(boxes_, [&](const Box& b) {
    return b.hi.x - b.lo.x < min_edge || b.hi.y - b.lo.y < min_edge || b.hi.z - b.lo.z < min_edge ||
           VolumeOf(b) < min_volume;
  });
  Recompute();
}

void FreeSpace::Recompute() {
  max_volume_ = 0;
  max_sorted_ = {0, 0, 0};
  for (const Box& b : boxes_) {
    max_volume_ = std::max(max_volume_, VolumeOf(b));
    Dims e{b.hi.x - b.lo.x, b.hi.y - b.lo.y, b.hi.z - b.lo.z};
    std::sort(e.begin(), e.end());
    for (int a = 0; a < 3; ++a) max_sorted_[a] = std::max(max_sorted_[a], e[a]);
  }
}

}  // namespace jp
