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

// The blended segment's piece holding t (index of its first point) and the offset into it.
std::pair<std::size_t, double> Piece(const std::vector<MotionPoint>& points, double t) {
  const auto after = std::upper_bound(points.begin(), points.end(), t,
                                      [](double v, const MotionPoint& p) { return v < p.time; });
  std::size_t i =
      after == points.begin() ? 0 : static_cast<std::size_t>(after - points.begin()) - 1;
  if (i + 1 >= points.size()) i = points.size() - 2;
  return {i, t - points[i].time};
}

// Position and velocity on a piecewise-quadratic path at t (clamped to its span).
std::pair<Joints, Joints> OnPoints(const std::vector<MotionPoint>& points, double t) {
  if (points.size() == 1 || t <= points.front().time) {
    return {points.front().q, points.front().velocity};
  }
  if (t >= points.back().time) return {points.back().q, points.back().velocity};
  const auto [i, tau] = Piece(points, t);
  const MotionPoint& a = points[i];
  const MotionPoint& b = points[i + 1];
  const double dt = b.time - a.time;
  Joints q{}, v{};
  for (int j = 0; j < 6; ++j) {
    const double accel = dt > 0 ? (b.velocity[j] - a.velocity[j]) / dt : 0;
    q[j] = a.q[j] + a.velocity[j] * tau + 0.5 * accel * tau * tau;
    v[j] = a.velocity[j] + accel * tau;
  }
  return {q, v};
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
  if (Blended()) return points.back().time;
  double total = 0;
  for (double d : durations) total += d;
  return total;
}

Joints Evaluate(const Segment& s, double t) {
  if (s.Blended()) return OnPoints(s.points, t).first;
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

Joints Velocity(const Segment& s, double t) {
  if (s.Blended()) return OnPoints(s.points, t).second;
  if (s.knots.size() < 2) return Joints{};
  t = std::max(t, 0.0);
  const std::size_t edges = s.knots.size() - 1;
  for (std::size_t e = 0; e < edges; ++e) {
    const double duration = e < s.durations.size() ? s.durations[e] : 0;
    if (t <= duration || e + 1 == edges) {
      const double ta = e < s.accel_times.size() ? s.accel_times[e] : duration / 2;
      if (duration <= 0 || ta <= 0 || t >= duration) return Joints{};
      const double peak = 1 / (duration - ta);  // d progress / dt at cruise
      const double rate = t < ta               ? peak * t / ta
                          : t <= duration - ta ? peak
                                               : peak * (duration - t) / ta;
      Joints v{};
      for (int j = 0; j < 6; ++j) v[j] = (s.knots[e + 1][j] - s.knots[e][j]) * rate;
      return v;
    }
    t -= duration;
  }
  return Joints{};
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

// The timing: T_i from the speed limits, then while some blends overlap their edge, those edges
// are slowed to the geometric mean of their time and the time the blends need (exact for a
// single edge: it lands on the triangle profile); after 200 rounds 0.1 % over it, after 1000
// 1 %, so the loop ends where neighbouring edges keep pushing each other.
std::optional<BlendedPath> Blend(const JointLimits& limits, const std::vector<Joints>& input) {
  std::vector<Joints> knots;
  for (const Joints& q : input) {
    if (knots.empty() || q != knots.back()) knots.push_back(q);
  }
  if (knots.size() < 2) return std::nullopt;
  const std::size_t n = knots.size() - 1;  // edges 1..n, knots 0..n
  std::vector<double> edge(n + 1, 0), blend(n + 1, 0);
  std::vector<Joints> velocity(n + 2, Joints{});  // velocity[i] on edge i; 0 and n+1 at rest
  for (std::size_t i = 1; i <= n; ++i) {
    for (int j = 0; j < 6; ++j) {
      edge[i] = std::max(edge[i], std::abs(knots[i][j] - knots[i - 1][j]) / limits.max_speed[j]);
    }
  }
  constexpr int kMaxRounds = 2000;
  bool settled = false;
  for (int round = 0; round < kMaxRounds && !settled; ++round) {
    for (std::size_t i = 1; i <= n; ++i) {
      for (int j = 0; j < 6; ++j) velocity[i][j] = (knots[i][j] - knots[i - 1][j]) / edge[i];
    }
    for (std::size_t k = 0; k <= n; ++k) {
      blend[k] = 0;
      for (int j = 0; j < 6; ++j) {
        blend[k] =
            std::max(blend[k], std::abs(velocity[k + 1][j] - velocity[k][j]) / limits.max_accel[j]);
      }
    }
    settled = true;
    const double over = round < 200 ? 1 : round < 1000 ? 1.001 : 1.01;
    for (std::size_t i = 1; i <= n; ++i) {
      const double need = 0.5 * (blend[i - 1] + blend[i]);
      if (need > edge[i] * (1 + 1e-12)) {
        edge[i] = std::sqrt(edge[i] * need) * over;
        settled = false;
      }
    }
  }
  if (!settled) return std::nullopt;
  // The loop may slow an edge more than its blends need (a neighbour's need fell since): each
  // edge is sped up in 2 % steps, down to its full-speed time, while the blends still fit
  // around it and its neighbours.
  std::vector<double> fastest(n + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    for (int j = 0; j < 6; ++j) {
      fastest[i] =
          std::max(fastest[i], std::abs(knots[i][j] - knots[i - 1][j]) / limits.max_speed[j]);
    }
  }
  auto velocity_on = [&](std::size_t i, int j) {  // i in 0..n+1
    return i == 0 || i > n ? 0.0 : (knots[i][j] - knots[i - 1][j]) / edge[i];
  };
  auto blend_at = [&](std::size_t k) {
    double b = 0;
    for (int j = 0; j < 6; ++j) {
      b = std::max(b, std::abs(velocity_on(k + 1, j) - velocity_on(k, j)) / limits.max_accel[j]);
    }
    return b;
  };
  auto fits = [&](std::size_t i) {  // edges i - 1, i, i + 1
    for (std::size_t e = std::max<std::size_t>(i, 2) - 1; e <= std::min(n, i + 1); ++e) {
      if (0.5 * (blend_at(e - 1) + blend_at(e)) > edge[e] * (1 + 1e-12)) return false;
    }
    return true;
  };
  for (int sweep = 0; sweep < 50; ++sweep) {
    bool faster = false;
    for (std::size_t i = 1; i <= n; ++i) {
      while (edge[i] * 0.98 >= fastest[i]) {
        const double was = edge[i];
        edge[i] *= 0.98;
        if (!fits(i)) {
          edge[i] = was;
          break;
        }
        faster = true;
      }
    }
    if (!faster) break;
  }
  for (std::size_t i = 1; i <= n; ++i) {
    for (int j = 0; j < 6; ++j) velocity[i][j] = velocity_on(i, j);
  }
  for (std::size_t k = 0; k <= n; ++k) blend[k] = blend_at(k);
  BlendedPath path;
  double tau = 0.5 * blend[0];  // knot 0's nominal time: the first blend starts at 0
  auto add = [&](double t, const Joints& q, const Joints& v) {
    if (!path.points.empty() && t <= path.points.back().time) return;  // an empty piece
    path.points.push_back({t, q, v});
  };
  for (std::size_t k = 0; k <= n; ++k) {
    if (k > 0) tau += edge[k];
    path.knot_times.push_back(tau);
    Joints in{}, out{};
    for (int j = 0; j < 6; ++j) {
      in[j] = knots[k][j] - velocity[k][j] * blend[k] / 2;
      out[j] = knots[k][j] + velocity[k + 1][j] * blend[k] / 2;
    }
    if (k == 0) in = knots[0];
    if (k == n) out = knots[n];
    if (k == 0) path.points.push_back({0, in, velocity[k]});
    else add(tau - blend[k] / 2, in, velocity[k]);
    add(tau + blend[k] / 2, out, velocity[k + 1]);
  }
  return path;
}

Segment Cut(const BlendedPath& path, double from, double to, Stage stage, double start_time,
            bool carrying, std::vector<Joints> via) {
  Segment s;
  s.stage = stage;
  s.start_time = start_time;
  s.carrying = carrying;
  s.knots = std::move(via);
  auto [q0, v0] = OnPoints(path.points, from);
  s.points.push_back({0, q0, v0});
  for (const MotionPoint& p : path.points) {
    // (a breakpoint within 1 ns of a cut is dropped: no piece that short)
    if (p.time > from + 1e-9 && p.time < to - 1e-9)
      s.points.push_back({p.time - from, p.q, p.velocity});
  }
  auto [q1, v1] = OnPoints(path.points, to);
  if (to >= path.Duration()) {
    q1 = path.points.back().q;
    v1 = path.points.back().velocity;
  }
  s.points.push_back({to - from, q1, v1});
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
