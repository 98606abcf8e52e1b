// Synchronised trapezoids: on every edge all joints share the duration and the acceleration
// time, so each joint follows q_a + (q_b - q_a) * s(t) with one normalised profile s; the
// joint-space path is the straight line between knots whatever the timing.
#include "executor/motion/trajectory.h"

#include <algorithm>
#include <cmath>

namespace jp::exec {
namespace {

// The normalised trapezoid s(t) in [0, 1] over [0, duration] with acceleration time ta.
double Progress(double t, double duration, double ta) {
  if (duration <= 0) return 1;
  t = std::clamp(t, 0.0, duration);
  if (ta <= 0) return t / duration;         // not produced by TimeEdge; a linear fallback
  const double peak = 1 / (duration - ta);  // normalised cruise speed
  const double accel = peak / ta;
  if (t < ta) return 0.5 * accel * t * t;
  if (t <= duration - ta) return 0.5 * accel * ta * ta + peak * (t - ta);
  const double left = duration - t;
  return 1 - 0.5 * accel * left * left;
}

}  // namespace

const char* StageName(Stage s) {
  switch (s) {
    case Stage::kPick: return "pick";
    case Stage::kLift: return "lift";
    case Stage::kTransfer: return "transfer";
    case Stage::kApproach: return "approach";
    case Stage::kPlace: return "place";
    case Stage::kRelease: return "release";
    case Stage::kRetreat: return "retreat";
    case Stage::kRegrasp: return "regrasp";
    case Stage::kHome: return "home";
  }
  return "?";
}

double Segment::Duration() const {
  double total = 0;
  for (double d : durations) total += d;
  return total;
}

Joints Evaluate(const Segment& s, double t) {
  if (s.knots.empty()) return Joints{};
  if (s.knots.size() == 1) return s.knots[0];  // a dwell
  t = std::max(t, 0.0);
  const std::size_t edges = s.knots.size() - 1;
  for (std::size_t e = 0; e < edges; ++e) {
    const double duration = e < s.durations.size() ? s.durations[e] : 0;
    if (t <= duration || e + 1 == edges) {
      const double ta = e < s.accel_times.size() ? s.accel_times[e] : duration / 2;
      const double u = Progress(t, duration, ta);
      Joints q{};
      for (int j = 0; j < 6; ++j) q[j] = s.knots[e][j] + (s.knots[e + 1][j] - s.knots[e][j]) * u;
      return q;
    }
    t -= duration;
  }
  return s.knots.back();
}

std::vector<JointSample> Sample(const Segment& s, double rate_hz) {
  const double duration = s.Duration();
  const double step = 1 / rate_hz;
  // Whole steps strictly inside the segment (a step landing within 1 ns of the end is the end).
  const auto inner = static_cast<long>(std::ceil(duration / step - 1e-6));
  std::vector<JointSample> out;
  out.reserve(static_cast<std::size_t>(std::max(inner, 0L)) + 1);
  for (long k = 0; k < inner; ++k) {
    const double t = static_cast<double>(k) * step;
    out.push_back({s.start_time + t, Evaluate(s, t)});
  }
  out.push_back({s.start_time + duration, Evaluate(s, duration)});
  return out;
}

// Per joint with distance d, speed limit v and acceleration limit a, a shared trapezoid of
// duration T and acceleration time ta reaches peak d / (T - ta) with acceleration
// d / (ta (T - ta)). With c = T - ta: c >= max d / v and ta * c >= K = max d / a, ta <= c.
// T = K / c + c is smallest at c = sqrt(K) (the triangle) and grows beyond it, so
// c = max(max d / v, sqrt(K)) and ta = K / c.
EdgeTiming TimeEdge(const JointLimits& limits, const Joints& a, const Joints& b) {
  double cruise = 0, k = 0;
  for (int j = 0; j < 6; ++j) {
    const double d = std::abs(b[j] - a[j]);
    cruise = std::max(cruise, d / limits.max_speed[j]);
    k = std::max(k, d / limits.max_accel[j]);
  }
  if (k <= 0) return {0, 0};  // zero-length edge
  const double c = std::max(cruise, std::sqrt(k));
  const double ta = k / c;
  return {c + ta, ta};
}

Segment TimeParameterise(Stage stage, const JointLimits& limits, std::vector<Joints> knots,
                         double start_time, bool carrying) {
  Segment s;
  s.stage = stage;
  s.start_time = start_time;
  s.carrying = carrying;
  for (std::size_t e = 0; e + 1 < knots.size(); ++e) {
    const EdgeTiming timing = TimeEdge(limits, knots[e], knots[e + 1]);
    s.durations.push_back(timing.duration);
    s.accel_times.push_back(timing.accel_time);
  }
  if (knots.size() == 1) {  // a dwell of zero length unless the caller sets it (see Dwell)
    s.durations.push_back(0);
    s.accel_times.push_back(0);
  }
  s.knots = std::move(knots);
  return s;
}

Segment Dwell(Stage stage, const Joints& q, double seconds, double start_time, bool carrying) {
  Segment s;
  s.stage = stage;
  s.start_time = start_time;
  s.carrying = carrying;
  s.knots = {q};
  s.durations = {seconds};
  s.accel_times = {seconds / 2};
  return s;
}

}  // namespace jp::exec
