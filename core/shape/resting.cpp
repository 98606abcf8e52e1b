#include "core/shape/resting.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

namespace jp {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

// Solid angle of triangle (a, b, c) seen from the origin (Van Oosterom and Strackee 1983).
double SolidAngle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = std::abs(a.dot(b.cross(c)));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2 * std::atan2(num, den);
}

// Point p (on the triangle's plane) inside or on triangle (a, b, c), with a relative tolerance.
bool InTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& normal) {
  const double scale = std::max({(b - a).norm(), (c - a).norm(), 1e-300});
  const double eps = -1e-9 * scale * scale;
  return normal.dot((b - a).cross(p - a)) >= eps && normal.dot((c - b).cross(p - b)) >= eps &&
         normal.dot((a - c).cross(p - c)) >= eps;
}

struct Face {
  Vec3 normal;
  double offset = 0;  // normal . x on the plane
  double solid_angle = 0;
  bool stable = false;
};

}  // namespace

std::vector<RestingFace> RestingFaces(const std::vector<Vec3>& points, const Vec3& centre) {
  std::vector<Kernel::Point_3> input;
  input.reserve(points.size());
  double extent = 0;
  for (const Vec3& p : points) {
    input.emplace_back(p.x(), p.y(), p.z());
    extent = std::max(extent, (p - centre).norm());
  }
  Mesh hull;
  if (points.size() < 4) return {};
  CGAL::convex_hull_3(input.begin(), input.end(), hull);
  if (hull.number_of_faces() == 0) return {};
  std::vector<Face> faces;
  double total = 0;
  for (Mesh::Face_index f : hull.faces()) {
    std::vector<Vec3> v;
    for (Mesh::Vertex_index vi : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      const Kernel::Point_3& q = hull.point(vi);
      v.emplace_back(q.x(), q.y(), q.z());
    }
    if (v.size() != 3) continue;  // convex_hull_3 triangulates
    Vec3 normal = (v[1] - v[0]).cross(v[2] - v[0]);
    if (normal.norm() == 0) continue;
    normal.normalize();
    const double angle = SolidAngle(v[0] - centre, v[1] - centre, v[2] - centre);
    total += angle;
    const double offset = normal.dot(v[0]);
    // The centre of mass's foot on the plane, inside this triangle: the face is stable.
    const Vec3 foot = centre - (normal.dot(centre) - offset) * normal;
    const bool inside = InTriangle(foot, v[0], v[1], v[2], normal);
    auto same = std::find_if(faces.begin(), faces.end(), [&](const Face& g) {
      return g.normal.dot(normal) > 1 - 1e-9 && std::abs(g.offset - offset) <= 1e-9 * extent;
    });
    if (same == faces.end()) {
      faces.push_back({normal, offset, angle, inside});
    } else {
      same->solid_angle += angle;
      same->stable = same->stable || inside;
    }
  }
  double stable_total = 0;
  for (const Face& f : faces) {
    if (f.stable) stable_total += f.solid_angle;
  }
  std::vector<RestingFace> out;
  if (stable_total <= 0 || total <= 0) return out;
  for (const Face& f : faces) {
    if (f.stable) out.push_back({f.normal, f.solid_angle / stable_total});
  }
  std::stable_sort(out.begin(), out.end(), [](const RestingFace& a, const RestingFace& b) {
    return a.probability > b.probability;
  });
  return out;
}

}  // namespace jp
