// Integer geometry. Every length is a count of ticks (the api layer picks the tick so that all
// given sizes are whole numbers of ticks), so overlap and containment tests are exact.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

namespace jp {

using Length = std::int64_t;  // ticks; at most kMaxTicks per axis
using Area = std::int64_t;    // kMaxTicks^2 fits
using Volume = __int128;      // kMaxTicks^3 fits

inline constexpr Length kMaxTicks = Length{1} << 30;

// Extents along x, y, z (z up).
using Dims = std::array<Length, 3>;

struct Point {
  Length x = 0, y = 0, z = 0;
  Length operator[](int axis) const { return axis == 0 ? x : axis == 1 ? y : z; }
  friend bool operator==(const Point&, const Point&) = default;
};

// Half-open axis-aligned box [lo, hi).
struct Box {
  Point lo, hi;
  friend bool operator==(const Box&, const Box&) = default;
};

inline Box BoxAt(const Point& p, const Dims& d) {
  return {p, {p.x + d[0], p.y + d[1], p.z + d[2]}};
}
inline Volume VolumeOf(const Dims& d) { return Volume{d[0]} * d[1] * d[2]; }
inline Volume VolumeOf(const Box& b) {
  return Volume{b.hi.x - b.lo.x} * (b.hi.y - b.lo.y) * (b.hi.z - b.lo.z);
}
inline Area BaseArea(const Dims& d) { return d[0] * d[1]; }

// Interiors intersect (touching faces do not count).
inline bool Overlaps(const Box& a, const Box& b) {
  return a.lo.x < b.hi.x && b.lo.x < a.hi.x && a.lo.y < b.hi.y && b.lo.y < a.hi.y &&
         a.lo.z < b.hi.z && b.lo.z < a.hi.z;
}
inline bool Contains(const Box& outer, const Box& inner) {
  return outer.lo.x <= inner.lo.x && outer.lo.y <= inner.lo.y && outer.lo.z <= inner.lo.z &&
         inner.hi.x <= outer.hi.x && inner.hi.y <= outer.hi.y && inner.hi.z <= outer.hi.z;
}
// Area of the intersection of the two boxes' projections on the xy plane.
inline Area FootprintOverlap(const Box& a, const Box& b) {
  Length dx = std::min(a.hi.x, b.hi.x) - std::max(a.lo.x, b.lo.x);
  Length dy = std::min(a.hi.y, b.hi.y) - std::max(a.lo.y, b.lo.y);
  return dx > 0 && dy > 0 ? dx * dy : 0;
}

}  // namespace jp
