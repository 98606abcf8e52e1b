#include "executor/kinematics/opw.h"

#include <cmath>

namespace jp::exec {
namespace {

// The paper's joint angles from the controller's (see OpwParams).
Joints PaperAngles(const OpwParams& p, const Joints& q) {
  Joints t{};
  for (int i = 0; i < 6; ++i) t[i] = p.signs[i] * q[i] - p.offsets[i];
  return t;
}

Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }

Eigen::Isometry3d Frame(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
  f.linear() = r;
  f.translation() = t;
  return f;
}

}  // namespace

std::array<Eigen::Isometry3d, 7> LinkFrames(const OpwParams& p, const Joints& q) {
  const Joints t = PaperAngles(p, q);
  const Eigen::Matrix3d r1 = Rz(t[0]);
  const double phi = t[1] + t[2];
  // In the arm's plane (x forward, z up) after joint 1; y carries the lateral offset b.
  const Eigen::Vector3d shoulder = r1 * Eigen::Vector3d(p.a1, p.b, p.c1);
  const Eigen::Vector3d elbow =
      r1 * Eigen::Vector3d(p.a1 + p.c2 * std::sin(t[1]), p.b, p.c1 + p.c2 * std::cos(t[1]));
  const Eigen::Vector3d forearm_start =
      elbow + r1 * Eigen::Vector3d(p.a2 * std::cos(phi), 0, -p.a2 * std::sin(phi));
  const Eigen::Vector3d wrist =
      forearm_start + r1 * Eigen::Vector3d(p.c3 * std::sin(phi), 0, p.c3 * std::cos(phi));
  const Eigen::Matrix3d r0c = r1 * Ry(phi);
  const Eigen::Matrix3d r4 = r0c * Rz(t[3]);
  const Eigen::Matrix3d r5 = r4 * Ry(t[4]);
  const Eigen::Matrix3d r0e = r5 * Rz(t[5]);
  return {Eigen::Isometry3d::Identity(),
          Frame(r1, shoulder),
          Frame(r1 * Ry(t[1]), elbow),
          Frame(r0c, forearm_start),
          Frame(r4, wrist),
          Frame(r5, wrist),
          Frame(r0e, wrist + p.c4 * r0e.col(2))};
}

Eigen::Isometry3d ForwardKinematics(const OpwParams& p, const Joints& q) {
  return LinkFrames(p, q)[6];
}

// Interim until the analytic solution lands (helper i11-kin replaces this): no branch.
IkSolutions InverseKinematics(const OpwParams&, const Eigen::Isometry3d&) { return {}; }

bool WithinLimits(const JointLimits& limits, const Joints& q) {
  for (int i = 0; i < 6; ++i) {
    if (!(q[i] >= limits.lower[i] && q[i] <= limits.upper[i])) return false;
  }
  return true;
}

std::optional<Joints> NearestSolution(const OpwParams&, const JointLimits&,
                                      const Eigen::Isometry3d&, const Joints&) {
  return std::nullopt;
}

}  // namespace jp::exec
