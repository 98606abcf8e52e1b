#include "executor/kinematics/opw.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace jp::exec {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2 * kPi;
// How far an acos argument may exceed 1 by rounding at the workspace boundary.
constexpr double kReachSlack = 1e-12;

// The paper's joint angles from the controller's (see OpwParams).
Joints PaperAngles(const OpwParams& p, const Joints& q) {
  Joints t{};
  for (int i = 0; i < 6; ++i) t[i] = p.signs[i] * q[i] - p.offsets[i];
  return t;
}

// To (-pi, pi].
double Normalised(double a) {
  double r = std::remainder(a, kTwoPi);  // [-pi, pi]
  if (r <= -kPi) r += kTwoPi;
  return r;
}

// The inverse of PaperAngles, normalised: q_i = (theta_i + offsets[i]) * signs[i].
Joints ControllerAngles(const OpwParams& p, const Joints& t) {
  Joints q{};
  for (int i = 0; i < 6; ++i) q[i] = Normalised((t[i] + p.offsets[i]) * p.signs[i]);
  return q;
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

// Brandstötter et al. 2014, Section III. The wrist centre c fixes joints 1-3 (two shoulder
// solutions for theta_1, two elbow solutions each); R_ce = R_0c^T R_0e, a ZYZ rotation, fixes
// joints 4-6 (two wrist solutions). Branch index: 4 * wrist_flip + 2 * shoulder_back + elbow,
// the paper's order (solutions i..iv, then their flips).
IkSolutions InverseKinematics(const OpwParams& p, const Eigen::Isometry3d& flange) {
  IkSolutions out;
  const Eigen::Matrix3d& r0e = flange.linear();
  const Eigen::Vector3d c = flange.translation() - p.c4 * r0e.col(2);
  const double radial_sq = c.x() * c.x() + c.y() * c.y() - p.b * p.b;
  if (!(radial_sq >= 0)) return out;  // inside the cylinder of radius b about axis 1
  const double nx1 = std::sqrt(radial_sq) - p.a1;
  const double cz1 = c.z() - p.c1;
  const double k_sq = p.a2 * p.a2 + p.c3 * p.c3;
  const double k = std::sqrt(k_sq);
  const double psi3 = std::atan2(p.a2, p.c3);
  const double azimuth = std::atan2(c.y(), c.x());
  const double lateral = std::atan2(p.b, nx1 + p.a1);
  const std::array<double, 2> theta1{azimuth - lateral, azimuth + lateral - kPi};
  // Shoulder -> wrist centre in the arm plane: in front (s1) or, turned by pi, behind (s2).
  const std::array<double, 2> reach_x{nx1, nx1 + 2 * p.a1};
  const std::array<double, 2> reach_dir{std::atan2(nx1, cz1), -std::atan2(nx1 + 2 * p.a1, cz1)};
  for (int back = 0; back < 2; ++back) {
    const double s_sq = reach_x[back] * reach_x[back] + cz1 * cz1;
    const double s = std::sqrt(s_sq);
    const double cos_elbow = (s_sq - p.c2 * p.c2 - k_sq) / (2 * p.c2 * k);
    const double cos_upper = (s_sq + p.c2 * p.c2 - k_sq) / (2 * s * p.c2);
    // Out of reach (or the wrist centre on the shoulder axis): no real solution. A rounding
    // excess at the workspace boundary itself is accepted.
    if (!(std::abs(cos_elbow) <= 1 + kReachSlack) || !(std::abs(cos_upper) <= 1 + kReachSlack)) {
      continue;
    }
    const double elbow = std::acos(std::clamp(cos_elbow, -1.0, 1.0));
    const double upper = std::acos(std::clamp(cos_upper, -1.0, 1.0));
    for (int down = 0; down < 2; ++down) {
      const double side = down ? -1 : 1;
      Joints t{};
      t[0] = theta1[back];
      // Mirrored for the back shoulder: the paper's theta_2,iii/iv = -+acos - atan2(...).
      t[1] = reach_dir[back] - side * upper;
      t[2] = side * elbow - psi3;
      const Eigen::Matrix3d rce = (Rz(t[0]) * Ry(t[1] + t[2])).transpose() * r0e;
      // theta_5 in [0, pi]; theta_4 from R_ce's third column. theta_6 from the remaining
      // rotation instead of the paper's third row, so the pose stays exact near theta_5 = 0
      // (where theta_4 is arbitrary and theta_4 + theta_6 is what matters).
      t[4] = std::atan2(std::hypot(rce(0, 2), rce(1, 2)), rce(2, 2));
      t[3] = std::atan2(rce(1, 2), rce(0, 2));
      const Eigen::Matrix3d r6 = (Rz(t[3]) * Ry(t[4])).transpose() * rce;
      t[5] = std::atan2(r6(1, 0), r6(0, 0));
      const int branch = 2 * back + down;
      Joints flipped = t;
      flipped[3] = t[3] + kPi;
      flipped[4] = -t[4];
      flipped[5] = t[5] - kPi;
      out.q[branch] = ControllerAngles(p, t);
      out.q[branch + 4] = ControllerAngles(p, flipped);
      const bool finite =
          std::all_of(t.begin(), t.end(), [](double v) { return std::isfinite(v); });
      out.valid[branch] = out.valid[branch + 4] = finite;
    }
  }
  return out;
}

bool WithinLimits(const JointLimits& limits, const Joints& q) {
  for (int i = 0; i < 6; ++i) {
    if (!(q[i] >= limits.lower[i] && q[i] <= limits.upper[i])) return false;
  }
  return true;
}

std::optional<double> NearestEquivalent(double q, double lower, double upper, double target) {
  // q + 2 pi k within [lower, upper]; the distance to target is convex in k, so the clamped
  // rounding is the nearest such k.
  const double k_min = std::ceil((lower - q) / kTwoPi);
  const double k_max = std::floor((upper - q) / kTwoPi);
  if (k_min > k_max) return std::nullopt;
  const double k = std::clamp(std::round((target - q) / kTwoPi), k_min, k_max);
  return q + kTwoPi * k;
}

std::optional<Joints> NearestSolution(const OpwParams& p, const JointLimits& limits,
                                      const Eigen::Isometry3d& flange, const Joints& previous) {
  const IkSolutions solutions = InverseKinematics(p, flange);
  std::optional<Joints> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int branch = 0; branch < 8; ++branch) {
    if (!solutions.valid[branch]) continue;
    Joints candidate{};
    double distance = 0;
    bool within = true;
    for (int i = 0; i < 6 && within; ++i) {
      // Per joint the nearest in-limit equivalent minimises that joint's difference, hence the
      // maximum over joints too.
      const std::optional<double> v =
          NearestEquivalent(solutions.q[branch][i], limits.lower[i], limits.upper[i], previous[i]);
      within = v.has_value();
      if (within) {
        candidate[i] = *v;
        distance = std::max(distance, std::abs(*v - previous[i]));
      }
    }
    if (within && distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

}  // namespace jp::exec
