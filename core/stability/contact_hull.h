// Shared by the load path (load_path.cpp) and the planners' incremental filter
// (stability_model.cpp), so both apply the same rules with the same arithmetic: the contact
// rectangles of a unit, the ratio split of its total onto them, and its margin to their hull.
#pragma once

#include <algorithm>
#include <optional>
#include <vector>

#include <boost/geometry/geometries/linestring.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include "core/model/geometry.h"

namespace jp::load_path {

// One contact rectangle of a unit's base (ticks); `support` is the box below, -1 the floor.
struct Contact {
  double x_lo = 0, y_lo = 0, x_hi = 0, y_hi = 0;
  double area = 0;
  int support = -1;
};

inline Contact ContactOf(const Box& upper, const Box& lower, int support) {
  const Length x_lo = std::max(upper.lo.x, lower.lo.x), x_hi = std::min(upper.hi.x, lower.hi.x);
  const Length y_lo = std::max(upper.lo.y, lower.lo.y), y_hi = std::min(upper.hi.y, lower.hi.y);
  return {static_cast<double>(x_lo),
          static_cast<double>(y_lo),
          static_cast<double>(x_hi),
          static_cast<double>(y_hi),
          static_cast<double>((x_hi - x_lo) * (y_hi - y_lo)),
          support};
}
inline Contact FloorContact(const Box& b) { return ContactOf(b, b, -1); }
// A base at z = 0 on a floor that is only `deck` (DeckOf; nullopt: the whole base): the part over
// the deck, nullopt when none is.
inline std::optional<Contact> FloorContact(const Box& b, const std::optional<Box>& deck) {
  if (!deck) return FloorContact(b);
  if (FootprintOverlap(b, *deck) <= 0) return std::nullopt;
  return ContactOf(b, *deck, -1);
}

// The convex hull of a unit's contact rectangles (Boost.Geometry), built once per unit. A single
// rectangle (a floor unit, a unit on one box: most units) is its own hull, and its signed
// distance is taken directly: building and measuring a Boost polygon for it was a quarter of
// a com-level pass.
class ContactHull {
 public:
  ContactHull() = default;
  explicit ContactHull(const std::vector<Contact>& contacts);
  bool empty() const { return count_ == 0; }
  // Signed distance from (x, y) to the hull's boundary, > 0 inside; NaN for no contacts.
  double Margin(double x, double y) const;

 private:
  using XY = boost::geometry::model::d2::point_xy<double>;
  int count_ = 0;
  Contact single_;                                   // count_ == 1
  boost::geometry::model::polygon<XY> hull_;         // count_ > 1
  boost::geometry::model::linestring<XY> boundary_;  // count_ > 1
};

// A share of a unit's total on one support, applied at `x`, `y` (the point of that contact
// rectangle nearest the unit's resultant).
struct Share {
  int support = -1;
  double force = 0, x = 0, y = 0;
};

// The ratio method (thesis Eq. 3-6): `total` split over the box contacts by area, each at the
// contact's point nearest (rx, ry). The floor's part is absorbed (no share).
void SplitByArea(double total, double rx, double ry, const std::vector<Contact>& contacts,
                 std::vector<Share>& shares);

inline double CentreX(const Box& b) { return 0.5 * static_cast<double>(b.lo.x + b.hi.x); }
inline double CentreY(const Box& b) { return 0.5 * static_cast<double>(b.lo.y + b.hi.y); }

}  // namespace jp::load_path
