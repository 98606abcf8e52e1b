#include "executor/kinematics/numeric_ik.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>

#include "executor/cell/reference_cells.h"
#include "executor/kinematics/opw.h"

namespace jp::exec {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The errors computed here, independently of the solver's own report.
double PositionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
double RotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// Joint values within limits, kept `margin` rad inside them.
Joints RandomWithin(const JointLimits& limits, double margin, std::mt19937_64& rng) {
  Joints q{};
  for (int i = 0; i < 6; ++i) {
    q[i] = std::uniform_real_distribution<double>(limits.lower[i] + margin,
                                                  limits.upper[i] - margin)(rng);
  }
  return q;
}

ForwardFn OpwForward(const OpwParams& p) {
  return [p](const Joints& q) { return ForwardKinematics(p, q); };
}

TEST(NumericIk, ConvergesFromANearbySeed) {
  std::mt19937_64 rng(17);
  for (const Cell& cell : {KukaKr120R2500Pro(), KukaKr150R3100_2()}) {
    const ForwardFn fk = OpwForward(cell.kinematics);
    int converged = 0;
    const int trials = 300;
    for (int trial = 0; trial < trials; ++trial) {
      const Joints q = RandomWithin(cell.limits, 0.2, rng);
      // Keep clear of the wrist singularity, where a nearby seed can legitimately end on the
      // other side of A5 = 0.
      if (std::abs(q[4]) < 0.2) continue;
      Joints seed = q;
      for (double& v : seed) v += std::uniform_real_distribution<double>(-0.1, 0.1)(rng);
      const Eigen::Isometry3d target = fk(q);
      const NumericIkResult r = NumericInverseKinematics(fk, cell.limits, target, seed);
      ASSERT_TRUE(r.converged) << cell.name << " trial " << trial << ": " << r.iterations
                               << " iterations, " << r.position_error << " m";
      converged += r.converged;
      EXPECT_LE(r.iterations, 30);
      EXPECT_LT(PositionError(fk(r.q), target), 1e-8);
      EXPECT_LT(RotationError(fk(r.q), target), 1e-9);
      EXPECT_NEAR(r.position_error, PositionError(fk(r.q), target), 1e-12);
      EXPECT_TRUE(WithinLimits(cell.limits, r.q));
    }
    EXPECT_GT(converged, trials / 2);
  }
}

// The calibrated arm is not quite OPW: its A4 axis tilted by 1 mrad and the wrist centre
// offset 2 mm sideways (no longer spherical), built as a KDL chain. The analytic solution of
// the nominal OPW model is a few mm off; the numeric IK on the true FK refines it.
TEST(NumericIk, RefinesTheAnalyticSolutionOfANonOpwArm) {
  const Cell cell = KukaKr120R2500Pro();
  const OpwParams& p = cell.kinematics;
  using KDL::Frame;
  using KDL::Joint;
  using KDL::Segment;
  using KDL::Vector;
  const auto revolute = [](const Vector& axis) {
    return Joint("", Vector::Zero(), axis, Joint::RotAxis);
  };
  KDL::Chain chain;
  chain.addSegment(Segment(Joint(Joint::None), Frame(Vector(0, 0, p.c1))));
  chain.addSegment(Segment(revolute(Vector(0, 0, -1)), Frame(Vector(p.a1, 0, 0))));
  chain.addSegment(Segment(revolute(Vector(0, 1, 0)), Frame(Vector(p.c2, 0, 0))));
  chain.addSegment(Segment(revolute(Vector(0, 1, 0)), Frame(Vector(p.c3, 0, -p.a2))));
  Vector tilted(-1, 0.001, 0);
  tilted.Normalize();
  chain.addSegment(Segment(revolute(tilted), Frame(Vector(0, 0.002, 0))));
  chain.addSegment(Segment(revolute(Vector(0, 1, 0))));
  chain.addSegment(
      Segment(revolute(Vector(-1, 0, 0)), Frame(KDL::Rotation::RotY(kPi / 2), Vector(p.c4, 0, 0))));
  const ForwardFn true_fk = [chain](const Joints& q) {
    KDL::ChainFkSolverPos_recursive solver(chain);
    KDL::JntArray q_kdl(6);
    for (int i = 0; i < 6; ++i) q_kdl(i) = q[i];
    KDL::Frame f;
    solver.JntToCart(q_kdl, f);
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      out.translation()[r] = f.p[r];
      for (int c = 0; c < 3; ++c) out.linear()(r, c) = f.M(r, c);
    }
    return out;
  };
  std::mt19937_64 rng(23);
  int refined = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Joints q = RandomWithin(cell.limits, 0.2, rng);
    if (std::abs(q[4]) < 0.2) continue;
    const Eigen::Isometry3d target = true_fk(q);
    const std::optional<Joints> analytic = NearestSolution(p, cell.limits, target, q);
    if (!analytic) continue;  // the nominal model puts it just beyond a limit
    const double analytic_error = PositionError(true_fk(*analytic), target);
    EXPECT_GT(analytic_error, 1e-4);  // the model error is visible
    const NumericIkResult r = NumericInverseKinematics(true_fk, cell.limits, target, *analytic);
    ASSERT_TRUE(r.converged) << trial;
    EXPECT_LT(PositionError(true_fk(r.q), target), 1e-8);
    EXPECT_LT(RotationError(true_fk(r.q), target), 1e-9);
    EXPECT_LE(r.iterations, 10);
    ++refined;
  }
  EXPECT_GT(refined, 50);
}

TEST(NumericIk, ReportsFailureForATargetOutOfReach) {
  const Cell cell = KukaKr150R3100_2();
  const ForwardFn fk = OpwForward(cell.kinematics);
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(6, 0, 1);
  NumericIkParams params;
  params.max_iterations = 100;
  const NumericIkResult r = NumericInverseKinematics(fk, cell.limits, target, cell.home, params);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LE(r.iterations, params.max_iterations);
  // The arm's reach is about 3.1 m, so at least 2.5 m remain; the report is the truth.
  EXPECT_GT(r.position_error, 2.5);
  EXPECT_NEAR(r.position_error, PositionError(fk(r.q), target), 1e-12);
  EXPECT_NEAR(r.rotation_error, RotationError(fk(r.q), target), 1e-9);
  EXPECT_TRUE(WithinLimits(cell.limits, r.q));
}

// A pose the arm reaches only with A5 beyond its limit: the solver stays within the limits and
// says it did not get there.
TEST(NumericIk, ClampsToLimitsAndReportsATargetBeyondThem) {
  const Cell cell = KukaKr120R2500Pro();
  const ForwardFn fk = OpwForward(cell.kinematics);
  const double deg = kPi / 180;
  const Joints beyond{0.3, -1.2, 1.4, 0, 150 * deg, 0};
  ASSERT_FALSE(WithinLimits(cell.limits, beyond));
  const Eigen::Isometry3d target = fk(beyond);
  // (Other branches reach it within limits, far from this seed: the solver is local.)
  Joints seed = beyond;
  seed[4] = 125 * deg;
  const NumericIkResult r = NumericInverseKinematics(fk, cell.limits, target, seed);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(WithinLimits(cell.limits, r.q));
  EXPECT_GT(r.position_error + r.rotation_error, 1e-3);
  EXPECT_NEAR(r.position_error, PositionError(fk(r.q), target), 1e-12);
}

TEST(NumericIk, ASeedAlreadyOnTargetTakesNoIteration) {
  const Cell cell = KukaKr120R2500Pro();
  const ForwardFn fk = OpwForward(cell.kinematics);
  const NumericIkResult r = NumericInverseKinematics(fk, cell.limits, fk(cell.home), cell.home);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.q, cell.home);
}

}  // namespace
}  // namespace jp::exec
