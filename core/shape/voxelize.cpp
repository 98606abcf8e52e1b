#include "core/shape/voxelize.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/shape/resting.h"

namespace jp {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kRing = 64;  // hull sample points per circle: the hull's faces stay near the solid

std::vector<Vec3> Ring(double radius, double z, int n = kRing) {
  std::vector<Vec3> out;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * kPi * k / n;
    out.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
  }
  return out;
}

void Append(std::vector<Vec3>& to, const std::vector<Vec3>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

std::vector<Vec3> BoxCorners(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> out;
  for (int k = 0; k < 8; ++k) {
    out.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  }
  return out;
}

}  // namespace

ShapeSource PrimitiveSource(const Primitive& p) {
  ShapeSource s;
  switch (p.kind) {
    case PrimitiveKind::kCylinder: {
      const double r = p.radius, h = p.height;
      s.kind = "cylinder";
      s.inside = [r, h](const Vec3& v) {
        return v.z() >= 0 && v.z() <= h && v.x() * v.x() + v.y() * v.y() <= r * r;
      };
      Append(s.hull_points, Ring(r, 0));
      Append(s.hull_points, Ring(r, h));
      break;
    }
    case PrimitiveKind::kSphere: {
      const double r = p.radius;
      s.kind = "sphere";
      s.inside = [r](const Vec3& v) { return v.squaredNorm() <= r * r; };
      constexpr int kLatitudes = 16;
      for (int k = 0; k <= kLatitudes; ++k) {
        const double polar = kPi * k / kLatitudes;
        Append(s.hull_points, Ring(r * std::sin(polar), r * std::cos(polar), 32));
      }
      break;
    }
    case PrimitiveKind::kTorus: {
      const double big = p.radius, tube = p.tube;
      s.kind = "torus";
      s.inside = [big, tube](const Vec3& v) {
        const double q = std::hypot(v.x(), v.y()) - big;
        return q * q + v.z() * v.z() <= tube * tube;
      };
      constexpr int kTube = 16;
      for (int k = 0; k < kTube; ++k) {
        const double a = 2 * kPi * k / kTube;
        Append(s.hull_points, Ring(big + tube * std::cos(a), tube * std::sin(a)));
      }
      break;
    }
    case PrimitiveKind::kLBlock: {
      const double x = p.size[0], y = p.size[1], z = p.size[2], t = p.thickness;
      s.kind = "l-block";
      s.inside = [x, y, z, t](const Vec3& v) {
        if (v.y() < 0 || v.y() > y || v.x() < 0 || v.z() < 0) return false;
        return (v.x() <= x && v.z() <= t) || (v.x() <= t && v.z() <= z);
      };
      Append(s.hull_points, BoxCorners({0, 0, 0}, {x, y, t}));
      Append(s.hull_points, BoxCorners({0, 0, 0}, {t, y, z}));
      break;
    }
  }
  return s;
}

PrincipalFrame PrincipalAxes(const std::vector<Vec3>& points) {
  PrincipalFrame f;
  if (points.empty()) return f;
  for (const Vec3& p : points) f.mean += p;
  f.mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) cov += (p - f.mean) * (p - f.mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  // Eigen sorts eigenvalues ascending: the largest spread becomes x, the smallest z.
  for (int k = 0; k < 3; ++k) f.axes.row(k) = solver.eigenvectors().col(2 - k).transpose();
  if (f.axes.determinant() < 0) f.axes.row(2) *= -1;
  return f;
}

Result<ShapePose> VoxelizePose(const ShapeSource& source, const Eigen::Matrix3d& rotation,
                               double voxel) {
  if (source.hull_points.empty() || !(voxel >= 1)) {
    return Status::InvalidArgument("shape has no extent");
  }
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vec3& p : source.hull_points) {
    const Vec3 w = rotation * p;
    lo = lo.cwiseMin(w);
    hi = hi.cwiseMax(w);
  }
  std::array<int, 3> n{};
  for (int a = 0; a < 3; ++a) {
    // Less a rounding slack: a solid of exactly k voxels turned by a float rotation is k long.
    const double cells = std::ceil((hi[a] - lo[a]) / voxel - 1e-9);
    if (cells > kMaxShapeCellsPerAxis) {
      return Status::InvalidArgument("shape is more than " + std::to_string(kMaxShapeCellsPerAxis) +
                                     " voxels long: use a larger voxel_mm");
    }
    n[a] = std::max(1, static_cast<int>(cells));
  }
  if (std::int64_t{n[0]} * n[1] * n[2] > kMaxShapeCells) {
    return Status::InvalidArgument("shape's voxel grid exceeds " + std::to_string(kMaxShapeCells) +
                                   " voxels: use a larger voxel_mm");
  }
  // Centre the grid on the hull's box so that the rounding is shared by both sides.
  const Vec3 origin = 0.5 * (lo + hi) - 0.5 * voxel * Vec3(n[0], n[1], n[2]);
  const Eigen::Matrix3d back = rotation.transpose();
  std::vector<std::uint8_t> full(static_cast<std::size_t>(n[0]) * n[1] * n[2], 0);
  std::array<int, 3> min_c{n[0], n[1], n[2]}, max_c{-1, -1, -1};
  for (int z = 0; z < n[2]; ++z) {
    for (int y = 0; y < n[1]; ++y) {
      for (int x = 0; x < n[0]; ++x) {
        const Vec3 centre = origin + voxel * Vec3(x + 0.5, y + 0.5, z + 0.5);
        if (!source.inside(back * centre)) continue;
        full[x + static_cast<std::size_t>(n[0]) * (y + static_cast<std::size_t>(n[1]) * z)] = 1;
        const std::array<int, 3> c{x, y, z};
        for (int a = 0; a < 3; ++a) {
          min_c[a] = std::min(min_c[a], c[a]);
          max_c[a] = std::max(max_c[a], c[a]);
        }
      }
    }
  }
  if (max_c[0] < 0) return Status::InvalidArgument("shape is thinner than one voxel: no voxel");
  ShapePose pose;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.rotation[3 * r + c] = rotation(r, c);
  }
  for (int a = 0; a < 3; ++a) pose.cells[a] = max_c[a] - min_c[a] + 1;
  const int nx = pose.cells[0], ny = pose.cells[1], nz = pose.cells[2];
  pose.occupied.assign(static_cast<std::size_t>(nx) * ny * nz, 0);
  pose.bottom.assign(static_cast<std::size_t>(nx) * ny, -1);
  pose.top.assign(static_cast<std::size_t>(nx) * ny, -1);
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const std::size_t from = (x + min_c[0]) + static_cast<std::size_t>(n[0]) *
                                                      ((y + min_c[1]) + n[1] * (z + min_c[2]));
        if (!full[from]) continue;
        pose.occupied[x + static_cast<std::size_t>(nx) * (y + static_cast<std::size_t>(ny) * z)] =
            1;
        ++pose.voxels;
        const int col = pose.Column(x, y);
        if (pose.bottom[col] < 0) pose.bottom[col] = z;
        pose.top[col] = z;
      }
    }
  }
  return pose;
}

std::array<double, 3> VoxelCentroid(const ShapePose& pose) {
  std::array<double, 3> sum{0, 0, 0};
  for (int z = 0; z < pose.cells[2]; ++z) {
    for (int y = 0; y < pose.cells[1]; ++y) {
      for (int x = 0; x < pose.cells[0]; ++x) {
        if (!pose.Occupied(x, y, z)) continue;
        sum[0] += x + 0.5;
        sum[1] += y + 0.5;
        sum[2] += z + 0.5;
      }
    }
  }
  const double n = std::max<double>(1, static_cast<double>(pose.voxels));
  return {sum[0] / n, sum[1] / n, sum[2] / n};
}

Result<Shape> BuildShape(const ShapeSource& source, Length voxel) {
  if (voxel < 1) return Status::InvalidArgument("voxel edge must be at least one tick");
  const double edge = static_cast<double>(voxel);
  // PCA of the solid (its voxel centres in the given frame), not of its hull points, whose
  // sampling would weigh the axes.
  Result<ShapePose> given = VoxelizePose(source, Eigen::Matrix3d::Identity(), edge);
  if (!given.ok()) return given.status();
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vec3& p : source.hull_points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::vector<Vec3> centres;
  {
    // Recover the given pose's voxel centres in the given frame (VoxelizePose's grid origin).
    Eigen::Vector3i n;
    for (int a = 0; a < 3; ++a) {
      n[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / edge - 1e-9)));
    }
    const Vec3 origin = 0.5 * (lo + hi) - 0.5 * edge * n.cast<double>();
    for (int z = 0; z < n[2]; ++z) {
      for (int y = 0; y < n[1]; ++y) {
        for (int x = 0; x < n[0]; ++x) {
          const Vec3 c = origin + edge * Vec3(x + 0.5, y + 0.5, z + 0.5);
          if (source.inside(c)) centres.push_back(c);
        }
      }
    }
  }
  const PrincipalFrame frame = PrincipalAxes(centres);
  std::vector<Vec3> aligned;
  aligned.reserve(source.hull_points.size());
  for (const Vec3& p : source.hull_points) aligned.push_back(frame.axes * (p - frame.mean));

  Shape shape;
  shape.kind = source.kind;
  shape.voxel = voxel;
  auto add = [&](const Eigen::Matrix3d& turn, double probability) -> Status {
    Result<ShapePose> pose = VoxelizePose(source, turn * frame.axes, edge);
    if (!pose.ok()) return pose.status();
    for (const ShapePose& known : shape.poses) {
      if (known.cells == pose->cells && known.occupied == pose->occupied) return Status::Ok();
    }
    pose->probability = probability;
    shape.poses.push_back(std::move(pose).value());
    return Status::Ok();
  };
  std::vector<RestingFace> faces = RestingFaces(aligned, Vec3::Zero());
  if (faces.size() > static_cast<std::size_t>(kMaxRestingFaces)) faces.resize(kMaxRestingFaces);
  for (const RestingFace& face : faces) {
    const Eigen::Matrix3d onto =
        Eigen::Quaterniond::FromTwoVectors(face.normal, -Vec3::UnitZ()).toRotationMatrix();
    for (int k = 0; k < kYawSteps; ++k) {
      const Eigen::Matrix3d yaw(Eigen::AngleAxisd(2 * kPi * k / kYawSteps, Vec3::UnitZ()));
      if (Status s = add(yaw * onto, face.probability); !s.ok()) return s;
    }
  }
  if (Status s = add(Eigen::Matrix3d::Identity(), 0); !s.ok()) return s;
  return shape;
}

Shape BoxShape(const Dims& size, Rotation rotation, Length voxel, VerticalAxes vertical) {
  Shape shape;
  shape.kind = "box";
  shape.voxel = voxel;
  for (const Dims& d : AllowedOrientations(size, rotation, vertical)) {
    ShapePose pose;
    for (int a = 0; a < 3; ++a) {
      pose.cells[a] = static_cast<int>((d[a] + voxel - 1) / voxel);
      // The permutation that maps the given axes onto these extents.
      for (int g = 0; g < 3; ++g) {
        pose.rotation[3 * a + g] = 0;
      }
    }
    std::array<bool, 3> used{false, false, false};
    for (int a = 0; a < 3; ++a) {
      for (int g = 0; g < 3; ++g) {
        if (!used[g] && size[g] == d[a]) {
          used[g] = true;
          pose.rotation[3 * a + g] = 1;
          break;
        }
      }
    }
    const int nx = pose.cells[0], ny = pose.cells[1], nz = pose.cells[2];
    pose.occupied.assign(static_cast<std::size_t>(nx) * ny * nz, 1);
    pose.bottom.assign(static_cast<std::size_t>(nx) * ny, 0);
    pose.top.assign(static_cast<std::size_t>(nx) * ny, nz - 1);
    pose.voxels = std::int64_t{nx} * ny * nz;
    pose.probability = 0;
    shape.poses.push_back(std::move(pose));
  }
  return shape;
}

}  // namespace jp
