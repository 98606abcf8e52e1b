// Inside tests on a closed triangle mesh: CGAL's Side_of_triangle_mesh over an AABB tree. The
// CGAL headers stay in this file and resting.cpp.
#include <memory>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include "core/shape/voxelize.h"

namespace jp {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Inside = CGAL::Side_of_triangle_mesh<Mesh, Kernel>;

// Owns the mesh the tree points into; shared by the copies of the std::function.
struct MeshInside {
  Mesh mesh;
  std::unique_ptr<Inside> side;
};

}  // namespace

Result<ShapeSource> MeshSource(const TriangleMesh& input) {
  if (input.triangles.empty()) return Status::InvalidArgument("mesh has no triangles");
  if (static_cast<std::int64_t>(input.triangles.size()) > kMaxMeshTriangles) {
    return Status::InvalidArgument("mesh has more than " + std::to_string(kMaxMeshTriangles) +
                                   " triangles");
  }
  std::vector<Kernel::Point_3> points;
  for (const auto& p : input.points) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      return Status::InvalidArgument("mesh has a non-finite coordinate");
    }
    points.emplace_back(p[0], p[1], p[2]);
  }
  std::vector<std::vector<std::size_t>> polygons;
  for (const auto& t : input.triangles) {
    for (int k : t) {
      if (k < 0 || static_cast<std::size_t>(k) >= points.size()) {
        return Status::InvalidArgument("mesh triangle refers to a missing vertex");
      }
    }
    polygons.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                        static_cast<std::size_t>(t[2])});
  }
  namespace PMP = CGAL::Polygon_mesh_processing;
  // STL repeats every vertex per triangle: merge them so that the soup becomes a surface.
  PMP::repair_polygon_soup(points, polygons);
  auto state = std::make_shared<MeshInside>();
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
    return Status::InvalidArgument("mesh is not a closed manifold surface");
  }
  PMP::polygon_soup_to_polygon_mesh(points, polygons, state->mesh);
  if (!CGAL::is_closed(state->mesh)) {
    return Status::InvalidArgument("mesh is not closed (it must bound a solid)");
  }
  state->side = std::make_unique<Inside>(state->mesh);
  ShapeSource source;
  source.kind = "mesh";
  for (const Kernel::Point_3& p : points) source.hull_points.emplace_back(p.x(), p.y(), p.z());
  source.inside = [state](const Vec3& v) {
    return (*state->side)(Kernel::Point_3(v.x(), v.y(), v.z())) != CGAL::ON_UNBOUNDED_SIDE;
  };
  return source;
}

}  // namespace jp
