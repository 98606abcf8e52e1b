// Forward and analytic inverse kinematics of an ortho-parallel 6R arm with a spherical wrist
// (Brandstötter, Angerer, Hofbaur, "An analytical solution of the inverse kinematics problem of
// industrial serial manipulators with an ortho-parallel basis and a spherical wrist", 2014).
// Poses are the flange in the robot's base frame (the tool offset is applied by the caller).
#pragma once

#include <array>
#include <optional>

#include <Eigen/Geometry>

#include "executor/cell/cell.h"

namespace jp::exec {

Eigen::Isometry3d ForwardKinematics(const OpwParams& p, const Joints& q);

// The wrist centre and the frames along the chain (base, after joints 1..6), for collision
// geometry: frames[0] is the base, frames[6] the flange.
std::array<Eigen::Isometry3d, 7> LinkFrames(const OpwParams& p, const Joints& q);

// All 8 branches (shoulder front/back x elbow up/down x wrist flip). valid[i] is false where the
// pose is out of reach for that branch (no real solution). Angles are normalised to (-pi, pi]
// before limits are considered. Branch index = 4 * flip + 2 * back + down, the paper's order:
// back = shoulder turned by pi (wrist centre behind axis 1), down = the elbow angle
// theta_3 + atan2(a2, c3) negative (elbow up for a front reach), flip = theta_5 <= 0.
struct IkSolutions {
  std::array<Joints, 8> q{};
  std::array<bool, 8> valid{};
};
IkSolutions InverseKinematics(const OpwParams& p, const Eigen::Isometry3d& flange);

bool WithinLimits(const JointLimits& limits, const Joints& q);

// The angle q + 2 pi k within [lower, upper] nearest `target`; nullopt when no k puts it there.
std::optional<double> NearestEquivalent(double q, double lower, double upper, double target);

// The solution within limits nearest `previous` (max abs joint difference), trying +-2pi on
// joints whose range exceeds 360 degrees (4 and 6 on KUKA arms); nullopt when none is.
std::optional<Joints> NearestSolution(const OpwParams& p, const JointLimits& limits,
                                      const Eigen::Isometry3d& flange, const Joints& previous);

}  // namespace jp::exec
