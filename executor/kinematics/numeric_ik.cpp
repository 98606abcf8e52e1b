#include "executor/kinematics/numeric_ik.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace jp::exec {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// Central-difference step for the Jacobian: its truncation (h^2) and rounding (eps / h) errors
// both stay near 1e-10, far below what the damped step needs.
constexpr double kJacobianStep = 1e-6;
// Damping beyond this means no step reduces the error any more: a local minimum (or a joint
// limit the target lies beyond).
constexpr double kMaxDamping = 1e12;

Vector6 ToVector(const Joints& q) { return Eigen::Map<const Vector6>(q.data()); }

Joints ToJoints(const Vector6& v) {
  Joints q{};
  Eigen::Map<Vector6>(q.data()) = v;
  return q;
}

// The rotation taking `from` to `to` in the base frame, as an angle-axis vector.
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from) {
  const Eigen::AngleAxisd aa(to * from.transpose());
  return aa.angle() * aa.axis();
}

// The 6-D pose error: position (m), then rotation (rad) as angle-axis, both in the base frame.
Vector6 PoseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& at) {
  Vector6 e;
  e.head<3>() = target.translation() - at.translation();
  e.tail<3>() = RotationVector(target.linear(), at.linear());
  return e;
}

// Columns: the flange's linear and angular velocity per unit joint rate (base frame), by central
// differences, so any FK will do.
Eigen::Matrix<double, 6, 6> NumericJacobian(const ForwardFn& fk, const Vector6& q) {
  Eigen::Matrix<double, 6, 6> jacobian;
  for (int i = 0; i < 6; ++i) {
    Vector6 plus = q, minus = q;
    plus[i] += kJacobianStep;
    minus[i] -= kJacobianStep;
    const Eigen::Isometry3d a = fk(ToJoints(plus)), b = fk(ToJoints(minus));
    jacobian.col(i).head<3>() = (a.translation() - b.translation()) / (2 * kJacobianStep);
    jacobian.col(i).tail<3>() = RotationVector(a.linear(), b.linear()) / (2 * kJacobianStep);
  }
  return jacobian;
}

Vector6 Clamped(const JointLimits& limits, Vector6 q) {
  for (int i = 0; i < 6; ++i) q[i] = std::clamp(q[i], limits.lower[i], limits.upper[i]);
  return q;
}

}  // namespace

// Levenberg-Marquardt on 1/2 |e(q)|^2 with Nielsen's damping update (Madsen, Nielsen, Tingleff,
// "Methods for non-linear least squares problems", 2004, Algorithm 3.16): the damped step
// (J^T J + mu I) dq = J^T e is taken when it reduces the error, mu shrinks by how well the
// linear model predicted the reduction, and grows geometrically after a rejected step. The
// layered paper's Algorithm 1 is the undamped pseudo-inverse step, which diverges near
// singularities; the damping keeps the step bounded there. Steps are clamped to the limits, and
// joints held at a limit the error pushes against.
NumericIkResult NumericInverseKinematics(const ForwardFn& fk, const JointLimits& limits,
                                         const Eigen::Isometry3d& target, const Joints& seed,
                                         const NumericIkParams& params) {
  NumericIkResult result;
  Vector6 q = Clamped(limits, ToVector(seed));
  Vector6 error = PoseError(target, fk(ToJoints(q)));
  const auto record = [&] {
    result.q = ToJoints(q);
    result.position_error = error.head<3>().norm();
    result.rotation_error = error.tail<3>().norm();
    result.converged = result.position_error <= params.position_tolerance &&
                       result.rotation_error <= params.rotation_tolerance;
  };
  record();
  Eigen::Matrix<double, 6, 6> jacobian = NumericJacobian(fk, q);
  Matrix6 normal = jacobian.transpose() * jacobian;
  double mu = params.initial_damping * std::max(normal.diagonal().maxCoeff(), 1e-12);
  double growth = 2;
  while (!result.converged && result.iterations < params.max_iterations && mu < kMaxDamping) {
    ++result.iterations;
    // Joints at a limit that the error would push further out are held (a simple active set):
    // solving without them gives the best step along the limit instead of a clamped one.
    Vector6 gradient = jacobian.transpose() * error;
    Matrix6 damped = normal + mu * Matrix6::Identity();
    for (int i = 0; i < 6; ++i) {
      if ((q[i] <= limits.lower[i] && gradient[i] < 0) ||
          (q[i] >= limits.upper[i] && gradient[i] > 0)) {
        gradient[i] = 0;
        damped.row(i).setZero();
        damped.col(i).setZero();
        damped(i, i) = 1;
      }
    }
    const Vector6 step = damped.ldlt().solve(gradient);
    const Vector6 next = Clamped(limits, q + step);
    const Vector6 taken = next - q;
    if (taken.norm() <= 1e-15 * (1 + q.norm())) break;  // pinned at the limits: no progress
    const Vector6 next_error = PoseError(target, fk(ToJoints(next)));
    // Gain ratio: the actual reduction of 1/2 |e|^2 over the one the linear model predicts for
    // the step actually taken (after clamping).
    const double actual = 0.5 * (error.squaredNorm() - next_error.squaredNorm());
    const double predicted = 0.5 * (error.squaredNorm() - (error - jacobian * taken).squaredNorm());
    const double gain = predicted > 0 ? actual / predicted : -1;
    if (gain > 0) {
      q = next;
      error = next_error;
      record();
      if (result.converged) break;
      jacobian = NumericJacobian(fk, q);
      normal = jacobian.transpose() * jacobian;
      mu *= std::max(1.0 / 3, 1 - std::pow(2 * gain - 1, 3));
      growth = 2;
    } else {
      mu *= growth;
      growth *= 2;
    }
  }
  return result;
}

}  // namespace jp::exec
