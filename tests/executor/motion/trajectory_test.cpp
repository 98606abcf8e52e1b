#include "executor/motion/trajectory.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace jp::exec {
namespace {

JointLimits Limits() {
  JointLimits l;
  for (int j = 0; j < 6; ++j) {
    l.lower[j] = -3;
    l.upper[j] = 3;
    l.max_speed[j] = 2.0 + 0.5 * j;
    l.max_accel[j] = 5.0 + j;
  }
  return l;
}

// Peak speed and acceleration of joint j over an edge, by the closed form of the profile.
double Peak(const EdgeTiming& t, double d) { return std::abs(d) / (t.duration - t.accel_time); }
double Accel(const EdgeTiming& t, double d) {
  return std::abs(d) / (t.accel_time * (t.duration - t.accel_time));
}

TEST(TimeEdge, LongMoveCruisesAtTheSlowestJointsSpeed) {
  const JointLimits l = Limits();
  const Joints a{}, b{2.0, 0.5, -0.3, 0, 0, 0};
  const EdgeTiming t = TimeEdge(l, a, b);
  // Joint 0 limits: cruise at 2 rad/s after 0.4 s of 5 rad/s^2: T = 2 / 2 + 0.4 = 1.4 s.
  EXPECT_NEAR(t.duration, 1.4, 1e-12);
  EXPECT_NEAR(t.accel_time, 0.4, 1e-12);
  for (int j = 0; j < 6; ++j) {
    EXPECT_LE(Peak(t, b[j] - a[j]), l.max_speed[j] + 1e-12) << j;
    EXPECT_LE(Accel(t, b[j] - a[j]), l.max_accel[j] + 1e-12) << j;
  }
  EXPECT_NEAR(Peak(t, 2.0), 2.0, 1e-12);  // the limiting joint reaches its limits
  EXPECT_NEAR(Accel(t, 2.0), 5.0, 1e-12);
}

TEST(TimeEdge, ShortMoveIsATriangle) {
  const JointLimits l = Limits();
  const Joints a{}, b{0.2, 0, 0, 0, 0, 0};
  const EdgeTiming t = TimeEdge(l, a, b);
  // 0.2 rad at 5 rad/s^2 never reaches 2 rad/s: T = 2 sqrt(0.2 / 5) = 0.4 s, ta = T / 2.
  EXPECT_NEAR(t.duration, 0.4, 1e-12);
  EXPECT_NEAR(t.accel_time, 0.2, 1e-12);
  EXPECT_LT(Peak(t, 0.2), l.max_speed[0]);
}

TEST(TimeEdge, TheSlowestJointSetsTheSharedTiming) {
  const JointLimits l = Limits();
  // Joint 5 (speed 4.5, accel 10) moves far, joint 0 (2, 5) a little: joint 5's distance needs
  // 3 / 4.5 + 0.45 s, joint 0's triangle 2 sqrt(0.5 / 5) = 0.63 s; T is the larger, shared.
  const Joints a{}, b{0.5, 0, 0, 0, 0, 3.0};
  const EdgeTiming t = TimeEdge(l, a, b);
  EXPECT_NEAR(t.duration, 3.0 / 4.5 + 0.45, 1e-12);
  for (int j : {0, 5}) {
    EXPECT_LE(Peak(t, b[j]), l.max_speed[j] + 1e-12);
    EXPECT_LE(Accel(t, b[j]), l.max_accel[j] + 1e-12);
  }
  // Synchronised: every joint is at the same fraction of its move at any time.
  Segment s = TimeParameterise(Stage::kTransfer, l, {a, b}, 0, false);
  for (double time : {0.1, 0.3, 0.7, 1.0}) {
    const Joints q = Evaluate(s, time);
    EXPECT_NEAR(q[0] / 0.5, q[5] / 3.0, 1e-12) << time;
  }
}

TEST(TimeEdge, ZeroLengthEdgeTakesNoTime) {
  const Joints a{0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  const EdgeTiming t = TimeEdge(Limits(), a, a);
  EXPECT_EQ(t.duration, 0);
  EXPECT_EQ(t.accel_time, 0);
  const Segment s = TimeParameterise(Stage::kLift, Limits(), {a, a, a}, 1, false);
  EXPECT_EQ(s.Duration(), 0);
  EXPECT_EQ(Evaluate(s, 0), a);
  const auto samples = Sample(s, 250);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].time, 1);
}

TEST(Evaluate, EndsOnTheKnotsAndIsMonotoneOnAnEdge) {
  const JointLimits l = Limits();
  const Joints a{}, b{1, -1, 0.5, 0, 0, 0}, c{1.5, -1, 0.5, 0.2, 0, 0};
  const Segment s = TimeParameterise(Stage::kTransfer, l, {a, b, c}, 0, false);
  ASSERT_EQ(s.durations.size(), 2u);
  EXPECT_EQ(Evaluate(s, 0), a);
  const Joints mid = Evaluate(s, s.durations[0]);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(mid[j], b[j], 1e-12);
  const Joints end = Evaluate(s, s.Duration() + 5);  // clamped
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(end[j], c[j], 1e-12);
  double previous = -1;
  for (int i = 0; i <= 100; ++i) {
    const double q0 = Evaluate(s, s.durations[0] * i / 100)[0];
    EXPECT_GE(q0, previous - 1e-15);
    previous = q0;
  }
  // Half way through a symmetric profile is half the distance.
  EXPECT_NEAR(Evaluate(s, s.durations[0] / 2)[0], 0.5, 1e-12);
}

TEST(Sample, StepsAtTheRateAndEndsOnTheEnd) {
  const JointLimits l = Limits();
  const Joints a{}, b{0.3, 0, 0, 0, 0, 0};
  const Segment s = TimeParameterise(Stage::kPlace, l, {a, b}, 10, true);
  const auto samples = Sample(s, 250);
  ASSERT_GE(samples.size(), 2u);
  EXPECT_EQ(samples.front().time, 10);
  EXPECT_NEAR(samples.back().time, 10 + s.Duration(), 1e-12);
  EXPECT_NEAR(samples.back().q[0], 0.3, 1e-12);
  for (std::size_t i = 1; i + 1 < samples.size(); ++i) {
    EXPECT_NEAR(samples[i].time - samples[i - 1].time, 0.004, 1e-12);
  }
  EXPECT_GT(samples.back().time - samples[samples.size() - 2].time, 0);
  EXPECT_LE(samples.back().time - samples[samples.size() - 2].time, 0.004 + 1e-12);
  EXPECT_EQ(samples.size(), static_cast<std::size_t>(std::ceil(s.Duration() * 250 - 1e-6)) + 1);
}

TEST(Dwell, HoldsItsKnot) {
  const Joints q{0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  const Segment s = Dwell(Stage::kRelease, q, 0.2, 3, false);
  EXPECT_DOUBLE_EQ(s.Duration(), 0.2);
  EXPECT_EQ(Evaluate(s, 0.1), q);
  const auto samples = Sample(s, 250);
  EXPECT_EQ(samples.size(), 51u);  // 0, 4 ms, ..., 200 ms
  EXPECT_NEAR(samples.back().time, 3.2, 1e-12);
  EXPECT_STREQ(StageName(s.stage), "release");
}

// The blended path's own pieces, read from its points: every piece within the speed and
// acceleration limits, each point where the previous piece's constant acceleration puts it.
void ExpectWithinLimits(const JointLimits& l, const std::vector<MotionPoint>& points) {
  ASSERT_GE(points.size(), 2u);
  EXPECT_EQ(points.front().time, 0);
  for (std::size_t k = 0; k < points.size(); ++k) {
    for (int j = 0; j < 6; ++j) {
      EXPECT_LE(std::abs(points[k].velocity[j]), l.max_speed[j] * (1 + 1e-12)) << k << " " << j;
    }
    if (k == 0) continue;
    const double dt = points[k].time - points[k - 1].time;
    ASSERT_GT(dt, 0) << k;
    for (int j = 0; j < 6; ++j) {
      const double v0 = points[k - 1].velocity[j], v1 = points[k].velocity[j];
      EXPECT_LE(std::abs(v1 - v0) / dt, l.max_accel[j] * (1 + 1e-9)) << k << " " << j;
      EXPECT_NEAR(points[k].q[j], points[k - 1].q[j] + 0.5 * (v0 + v1) * dt, 1e-12) << k;
    }
  }
}

// A worked example: joint 1 (2 rad/s, 5 rad/s^2) through 0, 1 and 2 rad. Rest to rest that is
// two trapezoids of 1 / 2 + 0.4 s each (1.8 s, stopping at 1 rad); blended it is the single
// trapezoid 0 -> 2: both edges at full speed (T = 0.5 s), blends of 2 / 5 = 0.4 s at the ends
// and none at the middle knot, 0.5 + 0.5 + 0.4 / 2 + 0.4 / 2 = 1.4 s, passing 1 rad at
// 2 rad/s at t = 0.7 s.
TEST(Blend, AWorkedExampleRunsThroughTheMiddleKnotAtFullSpeed) {
  const JointLimits l = Limits();
  const Joints a{}, b{1, 0, 0, 0, 0, 0}, c{2, 0, 0, 0, 0, 0};
  const auto path = Blend(l, {a, b, c});
  ASSERT_TRUE(path);
  EXPECT_NEAR(path->Duration(), 1.4, 1e-12);
  ASSERT_EQ(path->knot_times.size(), 3u);
  EXPECT_NEAR(path->knot_times[1], 0.7, 1e-12);
  const Segment s = Cut(*path, 0, path->Duration(), Stage::kTransfer, 0, false, {a, b, c});
  EXPECT_NEAR(Evaluate(s, 0.7)[0], 1, 1e-12);
  EXPECT_NEAR(Velocity(s, 0.7)[0], 2, 1e-12);
  EXPECT_EQ(Evaluate(s, 0), a);
  EXPECT_EQ(Evaluate(s, s.Duration()), c);
  EXPECT_EQ(Velocity(s, s.Duration()), Joints{});
  const Segment single = TimeParameterise(Stage::kTransfer, l, {a, c}, 0, false);
  EXPECT_NEAR(single.Duration(), 1.4, 1e-12);
  const Segment stops = TimeParameterise(Stage::kTransfer, l, {a, b, c}, 0, false);
  EXPECT_NEAR(stops.Duration(), 1.8, 1e-12);
  for (double t = 0; t < 1.4; t += 0.01)
    EXPECT_NEAR(Evaluate(s, t)[0], Evaluate(single, t)[0], 1e-12);
  ExpectWithinLimits(l, path->points);
}

// One edge blended is the rest-to-rest trapezoid, also when it is short (the triangle).
TEST(Blend, OneEdgeIsTheTrapezoid) {
  const JointLimits l = Limits();
  for (double d : {0.05, 0.3, 2.5}) {
    const Joints a{}, b{d, -0.5 * d, 0.2 * d, 0, 0, 0};
    const auto path = Blend(l, {a, b});
    ASSERT_TRUE(path);
    const Segment blended = Cut(*path, 0, path->Duration(), Stage::kLift, 0, false, {a, b});
    const Segment trapezoid = TimeParameterise(Stage::kLift, l, {a, b}, 0, false);
    EXPECT_NEAR(blended.Duration(), trapezoid.Duration(), 1e-9 * trapezoid.Duration()) << d;
    for (int i = 0; i <= 50; ++i) {
      const double t = trapezoid.Duration() * i / 50;
      for (int j = 0; j < 6; ++j) {
        EXPECT_NEAR(Evaluate(blended, t)[j], Evaluate(trapezoid, t)[j], 1e-9) << d << " " << t;
      }
    }
  }
}

// A right-angle corner: the blend cuts it (within |dv| b / 8 of the knot per joint), the path
// is quicker than stopping there, and every piece is within the limits.
TEST(Blend, CutsACornerWithinTheLimits) {
  const JointLimits l = Limits();
  const Joints a{}, b{1, 0, 0, 0, 0, 0}, c{1, 1, 0, 0, 0, 0};
  const auto path = Blend(l, {a, b, c});
  ASSERT_TRUE(path);
  ExpectWithinLimits(l, path->points);
  const Segment s = Cut(*path, 0, path->Duration(), Stage::kTransfer, 0, false, {});
  EXPECT_LT(s.Duration(), TimeParameterise(Stage::kTransfer, l, {a, b, c}, 0, false).Duration());
  const Joints mid = Evaluate(s, path->knot_times[1]);
  EXPECT_GT(std::abs(mid[0] - 1) + std::abs(mid[1]), 1e-3);  // it does not stop at b
  // The blend around b: from the last point before its nominal time to the next one; at
  // mid-blend the path is |dv| b / 8 from the knot, joint by joint.
  std::size_t in = 0;
  while (path->points[in + 1].time < path->knot_times[1]) ++in;
  const MotionPoint& p0 = path->points[in];
  const MotionPoint& p1 = path->points[in + 1];
  const double blend = p1.time - p0.time;
  EXPECT_NEAR(p0.time + blend / 2, path->knot_times[1], 1e-12);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(std::abs(mid[j] - b[j]), std::abs(p1.velocity[j] - p0.velocity[j]) * blend / 8,
                1e-12);
  }
  EXPECT_EQ(Evaluate(s, s.Duration()), c);
}

// Dense, uneven knots (as IK of a straight line gives, and an RRT path): every piece within
// the limits, no stop inside, ends exact.
TEST(Blend, ManyKnotsStayWithinTheLimits) {
  const JointLimits l = Limits();
  std::vector<Joints> knots;
  for (int k = 0; k <= 12; ++k) {
    const double u = k / 12.0;
    knots.push_back({2 * u, 0.3 * std::sin(5 * u), -u * u, 0.01 * k, 0, k % 3 == 0 ? 0.02 : 0});
  }
  const auto path = Blend(l, knots);
  ASSERT_TRUE(path);
  ExpectWithinLimits(l, path->points);
  EXPECT_EQ(path->points.front().q, knots.front());
  EXPECT_EQ(path->points.back().q, knots.back());
  EXPECT_EQ(path->points.back().velocity, Joints{});
  EXPECT_FALSE(Blend(l, {knots[0], knots[0]}));  // no motion: nothing to blend
}

// A trapezoid's velocity: 0 at the ends, the cruise speed d / (T - ta) in the middle, ramping
// linearly in between; the numerical derivative of Evaluate agrees.
TEST(Velocity, OfATrapezoidRampsCruisesAndStops) {
  const JointLimits l = Limits();
  const Joints a{}, b{2.0, 0.5, 0, 0, 0, 0};
  const Segment s = TimeParameterise(Stage::kTransfer, l, {a, b}, 0, false);
  const double T = s.durations[0], ta = s.accel_times[0];
  EXPECT_EQ(Velocity(s, 0), Joints{});
  EXPECT_EQ(Velocity(s, T), Joints{});
  EXPECT_NEAR(Velocity(s, T / 2)[0], 2.0 / (T - ta), 1e-12);
  EXPECT_NEAR(Velocity(s, ta / 2)[0], 0.5 * 2.0 / (T - ta), 1e-12);
  for (double t : {0.1, 0.5, T - 0.1}) {
    const double h = 1e-6;
    EXPECT_NEAR(Velocity(s, t)[1], (Evaluate(s, t + h)[1] - Evaluate(s, t - h)[1]) / (2 * h), 1e-6);
  }
}

// Cut pieces join in position and velocity and keep the path's clock.
TEST(Cut, PiecesJoinInPositionAndVelocity) {
  const JointLimits l = Limits();
  const Joints a{}, b{1, 0.5, 0, 0, 0, 0}, c{1.5, 1.5, -0.5, 0, 0, 0};
  const auto path = Blend(l, {a, b, c});
  ASSERT_TRUE(path);
  const double t1 = path->knot_times[1];
  const Segment first = Cut(*path, 0, t1, Stage::kLift, 2, true, {a, b});
  const Segment second = Cut(*path, t1, path->Duration(), Stage::kTransfer, 2 + t1, true, {b, c});
  EXPECT_NEAR(first.Duration() + second.Duration(), path->Duration(), 1e-12);
  EXPECT_EQ(first.points.back().q, second.points.front().q);
  EXPECT_EQ(first.points.back().velocity, second.points.front().velocity);
  EXPECT_GT(std::abs(first.points.back().velocity[0]), 0.1);  // moving through the cut
  ExpectWithinLimits(l, first.points);
  ExpectWithinLimits(l, second.points);
  const auto samples = Sample(second, 250);
  EXPECT_NEAR(samples.front().time, 2 + t1, 1e-12);
  EXPECT_EQ(samples.back().q, c);
}

}  // namespace
}  // namespace jp::exec
