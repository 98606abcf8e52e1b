// Voxel models of irregular items (thesis 002, §3-1-4 and Appendix B-2): a solid, given as an
// inside test and the points whose convex hull is its hull, is aligned by PCA, turned onto each
// of its most probable quasi-static resting faces, yawed in steps of pi/4 (Table 3-1) and
// voxelized (a voxel is occupied when its centre is inside). Coordinates are ticks (doubles);
// the api converts millimetres.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/model/instance.h"
#include "core/model/shape.h"
#include "core/model/status.h"

namespace jp {

using Vec3 = Eigen::Vector3d;

// A closed triangle mesh (what the api decodes from STL, OBJ or PLY).
struct TriangleMesh {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<int, 3>> triangles;  // indices into points
};
inline constexpr std::int64_t kMaxMeshTriangles = 200'000;

enum class PrimitiveKind { kCylinder, kSphere, kLBlock, kTorus };
// Dimensions in ticks. Cylinder: radius, height (axis z). Sphere: radius. Torus: radius (of the
// tube's centre circle), tube (the tube's radius < radius). L-block: size {x, y, z} and
// thickness: the union of [0,x]x[0,y]x[0,t] and [0,t]x[0,y]x[0,z].
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kCylinder;
  double radius = 0, height = 0, tube = 0, thickness = 0;
  std::array<double, 3> size{0, 0, 0};
};

struct ShapeSource {
  std::string kind;
  std::function<bool(const Vec3&)> inside;
  std::vector<Vec3> hull_points;  // the solid's convex hull is theirs
};

ShapeSource PrimitiveSource(const Primitive& primitive);
// Needs a closed mesh (CGAL's Side_of_triangle_mesh answers inside tests); mesh_inside.cpp.
Result<ShapeSource> MeshSource(const TriangleMesh& mesh);

// The principal axes of `points` (rows, largest spread first, right-handed) and their mean.
struct PrincipalFrame {
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Vec3 mean = Vec3::Zero();
};
PrincipalFrame PrincipalAxes(const std::vector<Vec3>& points);

// The voxelization of `source` at edge `voxel` ticks (>= 1) under `rotation` (given frame ->
// bin frame, about the origin), trimmed to its occupied voxels; fails past the bounds of
// core/model/shape.h.
Result<ShapePose> VoxelizePose(const ShapeSource& source, const Eigen::Matrix3d& rotation,
                               double voxel);

// Every pose: the kMaxRestingFaces most probable stable hull faces (resting.h) of the PCA-
// aligned solid, each yawed by kYawSteps steps of pi/4, then the PCA orientation itself (the
// fallback, §3-1-4); poses with the same occupancy are kept once.
Result<Shape> BuildShape(const ShapeSource& source, Length voxel);

// A cuboid item in an order with shapes: a box of ceil(size / voxel) voxels per axis, one pose
// per allowed orientation (the given one first).
Shape BoxShape(const Dims& size, Rotation rotation, Length voxel,
               VerticalAxes vertical = kAnyAxisVertical);

// The centroid of a pose's occupied voxels in voxel units from its grid's corner.
std::array<double, 3> VoxelCentroid(const ShapePose& pose);

}  // namespace jp
