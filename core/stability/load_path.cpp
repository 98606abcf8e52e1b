#include "core/stability/load_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

#include <boost/geometry.hpp>

#include "core/stability/contact_hull.h"

namespace jp {

namespace load_path {

ContactHull::ContactHull(const std::vector<Contact>& contacts)
    : count_(static_cast<int>(contacts.size())) {
  if (count_ == 0) return;
  if (count_ == 1) {
    single_ = contacts[0];
    return;
  }
  boost::geometry::model::multi_point<XY> corners;
  for (const Contact& c : contacts) {
    corners.push_back({c.x_lo, c.y_lo});
    corners.push_back({c.x_hi, c.y_lo});
    corners.push_back({c.x_hi, c.y_hi});
    corners.push_back({c.x_lo, c.y_hi});
  }
  boost::geometry::convex_hull(corners, hull_);
  boundary_.assign(hull_.outer().begin(), hull_.outer().end());  // a closed ring
}

double ContactHull::Margin(double x, double y) const {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  if (count_ == 1) {
    const Contact& r = single_;
    const double dx = std::max({r.x_lo - x, 0.0, x - r.x_hi});
    const double dy = std::max({r.y_lo - y, 0.0, y - r.y_hi});
    if (dx > 0 || dy > 0) return -std::hypot(dx, dy);  // outside
    return std::min({x - r.x_lo, r.x_hi - x, y - r.y_lo, r.y_hi - y});
  }
  const XY p(x, y);
  const double d = boost::geometry::distance(p, boundary_);
  return boost::geometry::within(p, hull_) ? d : -d;
}

void SplitByArea(double total, double rx, double ry, const std::vector<Contact>& contacts,
                 std::vector<Share>& shares) {
  shares.clear();
  double area = 0;
  for (const Contact& c : contacts) area += c.area;
  if (area <= 0) return;
  for (const Contact& c : contacts) {
    if (c.support < 0) continue;  // the floor absorbs its part
    shares.push_back({c.support, total * c.area / area, std::clamp(rx, c.x_lo, c.x_hi),
                      std::clamp(ry, c.y_lo, c.y_hi)});
  }
}

}  // namespace load_path

std::vector<LoadPathUnit> EvaluateLoadPath(const std::vector<Box>& boxes,
                                           const std::vector<double>& masses,
                                           const std::optional<Box>& deck) {
  using namespace load_path;
  const int n = static_cast<int>(boxes.size());
  std::unordered_map<Length, std::vector<int>> by_top;
  for (int i = 0; i < n; ++i) by_top[boxes[i].hi.z].push_back(i);
  // A unit's loads come from units whose base lies at its top, so descending top z visits every
  // unit after everything resting on it.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return boxes[a].hi.z > boxes[b].hi.z; });

  std::vector<double> carried(n, 0), moment_x(n, 0), moment_y(n, 0);
  std::vector<LoadPathUnit> out(n);
  std::vector<Contact> contacts;
  std::vector<Share> shares;
  for (int i : order) {
    const Box& b = boxes[i];
    contacts.clear();
    if (b.lo.z == 0) {
      if (std::optional<Contact> floor = FloorContact(b, deck)) contacts.push_back(*floor);
    } else if (auto it = by_top.find(b.lo.z); it != by_top.end()) {
      for (int j : it->second) {
        if (FootprintOverlap(b, boxes[j]) > 0) contacts.push_back(ContactOf(b, boxes[j], j));
      }
    }
    const double total = masses[i] + carried[i];
    const double rx = (masses[i] * CentreX(b) + moment_x[i]) / total;
    const double ry = (masses[i] * CentreY(b) + moment_y[i]) / total;
    out[i].load = carried[i];
    out[i].margin = ContactHull(contacts).Margin(rx, ry);
    SplitByArea(total, rx, ry, contacts, shares);
    for (const Share& s : shares) {
      carried[s.support] += s.force;
      moment_x[s.support] += s.force * s.x;
      moment_y[s.support] += s.force * s.y;
    }
  }
  return out;
}

std::array<double, 3> CentreOfGravity(const std::vector<Box>& boxes,
                                      const std::vector<double>& masses) {
  double total = 0;
  std::array<double, 3> moment{};
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    total += masses[i];
    moment[0] += masses[i] * load_path::CentreX(b);
    moment[1] += masses[i] * load_path::CentreY(b);
    moment[2] += masses[i] * 0.5 * static_cast<double>(b.lo.z + b.hi.z);
  }
  if (total <= 0) return {0, 0, 0};
  return {moment[0] / total, moment[1] / total, moment[2] / total};
}

}  // namespace jp
