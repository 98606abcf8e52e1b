// Numeric inverse kinematics for any serial arm given its forward kinematics: damped least
// squares with Levenberg-Marquardt damping adaptation (an improved form of the layered paper's
// Algorithm 1, Jacobian pseudo-inverse), joint limits enforced by clamping. Used to refine the
// analytic solution and for arms that are not OPW.
#pragma once

#include <functional>

#include <Eigen/Geometry>

#include "executor/cell/cell.h"

namespace jp::exec {

struct NumericIkParams {
  int max_iterations = 200;
  double position_tolerance = 1e-8;  // m
  double rotation_tolerance = 1e-9;  // rad
  double initial_damping = 1e-3;
};

struct NumericIkResult {
  Joints q{};
  bool converged = false;
  int iterations = 0;
  double position_error = 0;  // m
  double rotation_error = 0;  // rad
};

using ForwardFn = std::function<Eigen::Isometry3d(const Joints&)>;

NumericIkResult NumericInverseKinematics(const ForwardFn& fk, const JointLimits& limits,
                                         const Eigen::Isometry3d& target, const Joints& seed,
                                         const NumericIkParams& params = {});

}  // namespace jp::exec
