#include "executor/kinematics/opw.h"

#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>

#include "executor/cell/reference_cells.h"

namespace jp::exec {
namespace {

constexpr double kPi = 3.14159265358979323846;

double RotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

double PositionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

Joints RandomWithin(const JointLimits& limits, std::mt19937_64& rng) {
  Joints q{};
  for (int i = 0; i < 6; ++i) {
    q[i] = std::uniform_real_distribution<double>(limits.lower[i], limits.upper[i])(rng);
  }
  return q;
}

// Equal as angles (modulo 2 pi) on every joint.
bool SameAngles(const Joints& a, const Joints& b, double tolerance) {
  for (int i = 0; i < 6; ++i) {
    if (std::abs(std::remainder(a[i] - b[i], 2 * kPi)) > tolerance) return false;
  }
  return true;
}

// The KUKA arm as its URDF describes it (ROS-Industrial kuka_experimental), built from joint
// origins and axes only: A2 = 0 is the upper arm horizontal, A1 turns about -z, A4 and A6 about
// -x, and the flange frame is link 6 turned by 90 deg about y. Nothing here uses the OPW
// convention (offsets, signs, paper angles), so it checks that convention independently.
KDL::Chain KukaChain(const OpwParams& p) {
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
  chain.addSegment(Segment(revolute(Vector(-1, 0, 0))));
  chain.addSegment(Segment(revolute(Vector(0, 1, 0))));
  chain.addSegment(
      Segment(revolute(Vector(-1, 0, 0)), Frame(KDL::Rotation::RotY(kPi / 2), Vector(p.c4, 0, 0))));
  return chain;
}

Eigen::Isometry3d ToEigen(const KDL::Frame& f) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    out.translation()[r] = f.p[r];
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = f.M(r, c);
  }
  return out;
}

const std::vector<Cell>& Cells() {
  static const std::vector<Cell> cells{KukaKr120R2500Pro(), KukaKr150R3100_2()};
  return cells;
}

// At the paper's zero angles the arm stands straight up: the flange is at
// (a1 + a2, b, c1 + c2 + c3 + c4) with the base's orientation.
TEST(Opw, ForwardAtPaperZeroIsTheUprightArm) {
  OpwParams p{0.35, 0.041, 0, 0.675, 1.15, 1.0, 0.215, {}, {1, 1, 1, 1, 1, 1}};
  const Eigen::Isometry3d f = ForwardKinematics(p, Joints{});
  EXPECT_NEAR(f.translation().x(), 0.391, 1e-12);
  EXPECT_NEAR(f.translation().y(), 0, 1e-12);
  EXPECT_NEAR(f.translation().z(), 0.675 + 1.15 + 1.0 + 0.215, 1e-12);
  EXPECT_TRUE(f.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

// KUKA's zero (all axes 0): upper arm and forearm horizontal, the flange pointing forward at
// (a1 + c2 + c3 + c4, 0, c1 - a2); its z axis along world x.
TEST(Opw, KukaZeroIsTheArmStretchedForward) {
  const OpwParams& p = KukaKr120R2500Pro().kinematics;
  const Eigen::Isometry3d f = ForwardKinematics(p, Joints{});
  EXPECT_TRUE(f.translation().isApprox(Eigen::Vector3d(0.35 + 1.15 + 1.0 + 0.215, 0, 0.634), 1e-12))
      << f.translation().transpose();
  EXPECT_TRUE(f.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
}

TEST(Opw, ForwardMatchesAnIndependentKdlChain) {
  std::mt19937_64 rng(11);
  for (const Cell& cell : Cells()) {
    ASSERT_EQ(cell.kinematics.b, 0);  // the KUKA chain above has no lateral offset
    const KDL::Chain chain = KukaChain(cell.kinematics);
    KDL::ChainFkSolverPos_recursive solver(chain);
    KDL::JntArray q_kdl(6);
    // Within limits and beyond them (the formulas hold for any angle).
    JointLimits wide;
    wide.lower.fill(-2 * kPi);
    wide.upper.fill(2 * kPi);
    for (int trial = 0; trial < 4000; ++trial) {
      const Joints q = RandomWithin(trial % 2 ? cell.limits : wide, rng);
      for (int i = 0; i < 6; ++i) q_kdl(i) = q[i];
      KDL::Frame flange;
      ASSERT_GE(solver.JntToCart(q_kdl, flange), 0);
      const Eigen::Isometry3d expected = ToEigen(flange);
      const Eigen::Isometry3d actual = ForwardKinematics(cell.kinematics, q);
      ASSERT_LT(PositionError(actual, expected), 1e-12) << cell.name << " trial " << trial;
      ASSERT_LT(RotationError(actual, expected), 1e-12) << cell.name << " trial " << trial;
      // The link frames' origins: shoulder (A2), elbow (A3), wrist centre, flange.
      const std::array<Eigen::Isometry3d, 7> frames = LinkFrames(cell.kinematics, q);
      for (const auto& [frame, segments] :
           {std::pair{1, 2}, std::pair{2, 3}, std::pair{4, 4}, std::pair{6, 7}}) {
        KDL::Frame f;
        ASSERT_GE(solver.JntToCart(q_kdl, f, segments), 0);
        ASSERT_LT((frames[frame].translation() - ToEigen(f).translation()).norm(), 1e-12)
            << cell.name << " frame " << frame;
      }
    }
  }
}

// FK(IK(FK(q))) = FK(q) on every valid branch, and one branch is q itself.
void ExpectRoundTrips(const OpwParams& p, const JointLimits& sample_range, int trials,
                      uint64_t seed) {
  std::mt19937_64 rng(seed);
  int recovered = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Joints q = RandomWithin(sample_range, rng);
    const Eigen::Isometry3d target = ForwardKinematics(p, q);
    const IkSolutions solutions = InverseKinematics(p, target);
    bool found = false;
    for (int branch = 0; branch < 8; ++branch) {
      if (!solutions.valid[branch]) continue;
      const Eigen::Isometry3d reached = ForwardKinematics(p, solutions.q[branch]);
      ASSERT_LT(PositionError(reached, target), 1e-5) << "trial " << trial << " branch " << branch;
      ASSERT_LT(RotationError(reached, target), 1e-6) << "trial " << trial << " branch " << branch;
      for (double v : solutions.q[branch]) {
        ASSERT_GT(v, -kPi);
        ASSERT_LE(v, kPi);
      }
      found = found || SameAngles(solutions.q[branch], q, 1e-6);
    }
    recovered += found;
  }
  // Only a configuration within ~1e-6 rad of a singularity (theta_5 = 0, where theta_4 and
  // theta_6 trade off) could miss; random sampling essentially never hits one.
  EXPECT_GE(recovered, trials - 2);
}

TEST(Opw, EveryValidBranchRoundTripsOnTheReferenceCells) {
  for (const Cell& cell : Cells()) {
    SCOPED_TRACE(cell.name);
    ExpectRoundTrips(cell.kinematics, cell.limits, 5000, 7);
  }
}

// Arbitrary OPW arms, including a lateral offset b, negative lengths and other offsets/signs.
TEST(Opw, EveryValidBranchRoundTripsOnRandomArms) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> length(0.2, 1.5), offset(-0.3, 0.3), angle(-kPi, kPi);
  JointLimits any;
  any.lower.fill(-kPi);
  any.upper.fill(kPi);
  for (int arm = 0; arm < 20; ++arm) {
    OpwParams p{offset(rng), offset(rng), offset(rng),          length(rng),
                length(rng), length(rng), 0.1 + 0.2 * (arm % 2)};
    for (int i = 0; i < 6; ++i) {
      p.offsets[i] = angle(rng);
      p.signs[i] = rng() % 2 ? 1 : -1;
    }
    SCOPED_TRACE(arm);
    ExpectRoundTrips(p, any, 500, arm);
  }
}

TEST(Opw, GenericPoseHasEightDistinctBranches) {
  const Cell cell = KukaKr120R2500Pro();
  const Joints q{0.3, -1.5, 2.2, 0.4, 0.8, -0.5};
  const IkSolutions solutions =
      InverseKinematics(cell.kinematics, ForwardKinematics(cell.kinematics, q));
  std::set<std::tuple<long, long, long, long, long, long>> distinct;
  for (int branch = 0; branch < 8; ++branch) {
    ASSERT_TRUE(solutions.valid[branch]) << branch;
    const Joints& s = solutions.q[branch];
    const auto key = [](double v) { return std::lround(v * 1e6); };
    distinct.insert({key(s[0]), key(s[1]), key(s[2]), key(s[3]), key(s[4]), key(s[5])});
  }
  EXPECT_EQ(distinct.size(), 8u);
  // The paper's branch layout: 0-3 front, front, back, back; 4-7 the same with the wrist
  // flipped (theta_5 = A5 of opposite sign, A4 and A6 turned by pi).
  for (int branch = 0; branch < 4; ++branch) {
    const Joints& a = solutions.q[branch];
    const Joints& b = solutions.q[branch + 4];
    EXPECT_NEAR(a[0], b[0], 1e-12);
    EXPECT_NEAR(a[1], b[1], 1e-12);
    EXPECT_NEAR(a[2], b[2], 1e-12);
    EXPECT_NEAR(a[4], -b[4], 1e-12);
    EXPECT_NEAR(std::abs(std::remainder(a[3] - b[3], 2 * kPi)), kPi, 1e-9);
  }
  EXPECT_NEAR(solutions.q[0][0], solutions.q[1][0], 1e-12);
  EXPECT_NEAR(std::abs(std::remainder(solutions.q[0][0] - solutions.q[2][0], 2 * kPi)), kPi, 1e-9);
  // The configuration itself is the front shoulder, elbow-up, non-flipped branch (A5 > 0).
  EXPECT_TRUE(SameAngles(solutions.q[0], q, 1e-9));
}

TEST(Opw, PosesOutOfReachHaveNoBranch) {
  for (const Cell& cell : Cells()) {
    for (const Eigen::Vector3d& where :
         {Eigen::Vector3d(4, 0, 1), Eigen::Vector3d(0, -3.5, 0.5), Eigen::Vector3d(0, 0, 4.5)}) {
      Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();
      flange.translation() = where;
      const IkSolutions solutions = InverseKinematics(cell.kinematics, flange);
      for (int branch = 0; branch < 8; ++branch) EXPECT_FALSE(solutions.valid[branch]) << branch;
      EXPECT_FALSE(NearestSolution(cell.kinematics, cell.limits, flange, cell.home).has_value());
    }
  }
}

TEST(Opw, WithinLimitsChecksEveryJointInclusively) {
  const JointLimits limits = KukaKr120R2500Pro().limits;
  EXPECT_TRUE(WithinLimits(limits, limits.lower));
  EXPECT_TRUE(WithinLimits(limits, limits.upper));
  for (int i = 0; i < 6; ++i) {
    Joints q = limits.lower;
    q[i] -= 1e-9;
    EXPECT_FALSE(WithinLimits(limits, q)) << i;
    q = limits.upper;
    q[i] = std::nan("");
    EXPECT_FALSE(WithinLimits(limits, q)) << i;
  }
}

TEST(Opw, NearestEquivalentStaysWithinLimits) {
  const double deg = kPi / 180;
  // A4 of +-350 deg: -60 deg is also 300 deg; pick the one nearer the target.
  EXPECT_NEAR(*NearestEquivalent(-60 * deg, -350 * deg, 350 * deg, 280 * deg), 300 * deg, 1e-12);
  EXPECT_NEAR(*NearestEquivalent(-60 * deg, -350 * deg, 350 * deg, 0), -60 * deg, 1e-12);
  // 300 deg would be nearer 340 but -420 deg is out of range; only -60 and 300 are in.
  EXPECT_NEAR(*NearestEquivalent(-60 * deg, -350 * deg, 350 * deg, -400 * deg), -60 * deg, 1e-12);
  // A1 of +-185: 178 deg is also -182 deg.
  EXPECT_NEAR(*NearestEquivalent(178 * deg, -185 * deg, 185 * deg, -170 * deg), -182 * deg, 1e-12);
  // Out of a narrow range in every turn.
  EXPECT_FALSE(NearestEquivalent(100 * deg, -155 * deg, 35 * deg, 0).has_value());
}

TEST(Opw, NearestSolutionKeepsThePreviousConfigurationsBranch) {
  std::mt19937_64 rng(5);
  for (const Cell& cell : Cells()) {
    SCOPED_TRACE(cell.name);
    int kept = 0, trials = 2000;
    for (int trial = 0; trial < trials; ++trial) {
      const Joints q = RandomWithin(cell.limits, rng);
      // Exactly q when q's own pose is asked for, from q (the +-2 pi variants included: q may
      // have A4 or A6 beyond +-180 deg).
      const Eigen::Isometry3d target = ForwardKinematics(cell.kinematics, q);
      const std::optional<Joints> same = NearestSolution(cell.kinematics, cell.limits, target, q);
      ASSERT_TRUE(same.has_value());
      for (int i = 0; i < 6; ++i) ASSERT_NEAR((*same)[i], q[i], 1e-7) << i;
      // A small step away: the solution is the step, not another branch.
      Joints next = q;
      for (double& v : next) v += std::uniform_real_distribution<double>(-0.01, 0.01)(rng);
      if (!WithinLimits(cell.limits, next)) continue;
      const std::optional<Joints> stepped = NearestSolution(
          cell.kinematics, cell.limits, ForwardKinematics(cell.kinematics, next), q);
      ASSERT_TRUE(stepped.has_value());
      double distance = 0;
      for (int i = 0; i < 6; ++i) distance = std::max(distance, std::abs((*stepped)[i] - q[i]));
      // Near theta_5 = 0 the wrist may legitimately trade A4 against A6 for a shorter move.
      kept += distance <= 0.0100001;
      EXPECT_LE(distance, 0.0100001 + (std::abs(next[4]) < 0.05 ? 0.1 : 0)) << trial;
      EXPECT_TRUE(WithinLimits(cell.limits, *stepped));
    }
    EXPECT_GT(kept, trials * 9 / 10);
  }
}

// A target whose only in-limit configurations need A6 beyond 180 deg is still reached.
TEST(Opw, NearestSolutionUsesTurnsBeyondHalfARevolution) {
  const Cell cell = KukaKr120R2500Pro();
  const double deg = kPi / 180;
  const Joints q{0.2, -1.4, 1.5, 0.1, 0.9, 300 * deg};
  const std::optional<Joints> s =
      NearestSolution(cell.kinematics, cell.limits, ForwardKinematics(cell.kinematics, q), q);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR((*s)[5], 300 * deg, 1e-9);
  // From a previous configuration at A6 = -100 deg the same pose is taken at -60 deg instead.
  Joints previous = q;
  previous[5] = -100 * deg;
  const std::optional<Joints> t = NearestSolution(cell.kinematics, cell.limits,
                                                  ForwardKinematics(cell.kinematics, q), previous);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR((*t)[5], -60 * deg, 1e-9);
}

}  // namespace
}  // namespace jp::exec
