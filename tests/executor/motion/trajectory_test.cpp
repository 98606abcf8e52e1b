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

}  // namespace
}  // namespace jp::exec
