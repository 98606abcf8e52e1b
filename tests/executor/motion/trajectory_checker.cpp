#include "tests/executor/motion/trajectory_checker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include "executor/kinematics/opw.h"

namespace jp::exec::testing {
namespace {

constexpr double kClearance = 0.001;

std::string Format(const char* fmt, double a, double b, double c, int j) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, j);
  return buf;
}

struct Solid {
  std::string name;
  double top_z = 0;
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::AlignedBox3d bounds;  // world, from FCL's AABB: a cheap first test
};

void Bound(Solid& s) {
  fcl::CollisionObjectd object(s.geometry, s.pose);
  object.computeAABB();
  s.bounds = Eigen::AlignedBox3d(object.getAABB().min_, object.getAABB().max_);
}

// A box of `size` centred at `centre`, shrunk by the clearance on every face.
Solid ObstacleBox(std::string name, const Eigen::Isometry3d& centre, Eigen::Vector3d size) {
  Solid s;
  s.name = std::move(name);
  s.pose = centre;
  double top = -1e9;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner(c & 1 ? size.x() / 2 : -size.x() / 2,
                                 c & 2 ? size.y() / 2 : -size.y() / 2,
                                 c & 4 ? size.z() / 2 : -size.z() / 2);
    top = std::max(top, (centre * corner).z());
  }
  s.top_z = top;
  size -= Eigen::Vector3d::Constant(2 * kClearance);
  s.geometry = std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z());
  Bound(s);
  return s;
}

Eigen::Isometry3d Translated(const Eigen::Isometry3d& frame, const Eigen::Vector3d& local) {
  Eigen::Isometry3d t = frame;
  t.translation() = frame * local;
  return t;
}

Eigen::Isometry3d BinBox(const Cell& cell, const BoxPose& p, double height) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).matrix();
  t.translation() = Eigen::Vector3d(p.x, p.y, p.z + height / 2);
  return cell.bin * t;
}

// The solid's axis from p to q (capsule / cylinder along local z).
Eigen::Isometry3d Between(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = 0.5 * (p + q);
  if ((q - p).norm() > 1e-12) {
    t.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), q - p).matrix();
  }
  return t;
}

bool Collide(const Solid& a, const Solid& b) {
  if (!a.bounds.intersects(b.bounds)) return false;
  fcl::CollisionObjectd oa(a.geometry, a.pose), ob(b.geometry, b.pose);
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(&oa, &ob, request, result) > 0;
}

// The arm at q: capsules for the base column, shoulder, upper arm, elbow, forearm, wrist; the
// tool cylinder; the carried box when `box` is given.
std::vector<Solid> Arm(const Cell& cell, const Joints& q,
                       const std::optional<std::array<double, 3>>& box) {
  const OpwParams& k = cell.kinematics;
  const auto f = LinkFrames(k, q);
  const Eigen::Vector3d p0 = cell.base.translation();
  const Eigen::Vector3d top = cell.base * Eigen::Vector3d(0, 0, k.c1);
  const Eigen::Vector3d shoulder = cell.base * f[1].translation();
  const Eigen::Vector3d elbow = cell.base * f[2].translation();
  const Eigen::Vector3d fore = cell.base * f[3].translation();
  const Eigen::Vector3d wrist = cell.base * f[4].translation();
  const Eigen::Isometry3d flange = cell.base * f[6];
  const Eigen::Isometry3d face = flange * cell.tool;
  std::vector<Solid> parts;
  auto capsule = [&](const char* name, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                     double r) {
    Solid s;
    s.name = name;
    s.geometry = std::make_shared<fcl::Capsuled>(r, std::max((b - a).norm(), 1e-6));
    s.pose = Between(a, b);
    parts.push_back(std::move(s));
  };
  capsule("base", p0, top, 0.35);
  capsule("shoulder", top, shoulder, 0.25);
  capsule("upper arm", shoulder, elbow, 0.20);
  capsule("elbow", elbow, fore, 0.18);
  capsule("forearm", fore, wrist, 0.13);
  const double wrist_r = 0.10;
  capsule("wrist", wrist, wrist + std::max(0.0, k.c4 - wrist_r) * flange.linear().col(2), wrist_r);
  const double tool_len = (face.translation() - flange.translation()).norm();
  if (tool_len > 1e-6) {
    Solid s;
    s.name = "tool";
    s.geometry = std::make_shared<fcl::Cylinderd>(0.06, tool_len);
    s.pose = Between(flange.translation(), face.translation());
    parts.push_back(std::move(s));
  }
  if (box) {
    Solid s;
    s.name = "carried box";
    s.geometry = std::make_shared<fcl::Boxd>((*box)[0], (*box)[1], (*box)[2]);
    s.pose = Translated(face, Eigen::Vector3d(0, 0, (*box)[2] / 2));
    parts.push_back(std::move(s));
  }
  for (Solid& s : parts) Bound(s);
  return parts;
}

// A blended segment's position and velocity at t from its points, by this checker's own
// reading of the format (constant acceleration between consecutive points).
std::pair<Joints, Joints> OnPoints(const Segment& s, double t) {
  const auto& p = s.points;
  if (t <= p.front().time) return {p.front().q, p.front().velocity};
  if (t >= p.back().time) return {p.back().q, p.back().velocity};
  std::size_t i = 0;
  while (i + 2 < p.size() && p[i + 1].time <= t) ++i;
  const double tau = t - p[i].time, dt = p[i + 1].time - p[i].time;
  Joints q{}, v{};
  for (int j = 0; j < 6; ++j) {
    const double a = (p[i + 1].velocity[j] - p[i].velocity[j]) / dt;
    q[j] = p[i].q[j] + p[i].velocity[j] * tau + 0.5 * a * tau * tau;
    v[j] = p[i].velocity[j] + a * tau;
  }
  return {q, v};
}

// The segment's samples at rate_hz from its start, the last on its end. Blended segments are
// evaluated by OnPoints; rest-to-rest ones by the planner's Evaluate (their closed form is
// checked by tests/executor/motion/trajectory_test.cpp).
std::vector<JointSample> OwnSample(const Segment& s, double rate_hz) {
  if (!s.Blended()) return Sample(s, rate_hz);
  std::vector<JointSample> out;
  const double end = s.points.back().time;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    if (t >= end - 1e-9) break;
    out.push_back({s.start_time + t, OnPoints(s, t).first});
  }
  out.push_back({s.start_time + end, s.points.back().q});
  return out;
}

Joints StartVelocity(const Segment& s) {
  return s.Blended() ? s.points.front().velocity : Joints{};
}
Joints EndVelocity(const Segment& s) { return s.Blended() ? s.points.back().velocity : Joints{}; }
Joints StartPosition(const Segment& s) { return s.Blended() ? s.points.front().q : Evaluate(s, 0); }
Joints EndPosition(const Segment& s) {
  return s.Blended() ? s.points.back().q : Evaluate(s, s.Duration());
}

}  // namespace

std::vector<std::string> CheckPoints(const JointLimits& limits,
                                     const std::vector<Segment>& segments, int max_problems) {
  std::vector<std::string> problems;
  auto report = [&](std::string p) {
    if (static_cast<int>(problems.size()) < max_problems) problems.push_back(std::move(p));
  };
  auto slack = [](double limit) { return limit * (1 + 1e-6) + 1e-9; };
  for (std::size_t n = 0; n < segments.size(); ++n) {
    const Segment& s = segments[n];
    if (!s.Blended()) continue;
    const auto& p = s.points;
    const double i = static_cast<double>(n);
    if (p.size() < 2 || p.front().time != 0) {
      report(
          Format("segment %.0f: fewer than 2 points or not starting at t=0%.0f%.0f%d", i, 0, 0, 0));
      continue;
    }
    for (std::size_t k = 0; k < p.size(); ++k) {
      for (int j = 0; j < 6; ++j) {
        if (std::abs(p[k].velocity[j]) > slack(limits.max_speed[j])) {
          report(Format("segment %.0f: speed %.6f rad/s over the limit %.6f on joint %d", i,
                        p[k].velocity[j], limits.max_speed[j], j + 1));
        }
        if (p[k].q[j] < limits.lower[j] - 1e-9 || p[k].q[j] > limits.upper[j] + 1e-9) {
          report(Format("segment %.0f: point q=%.6f outside the limits (lower %.4f) on joint %d", i,
                        p[k].q[j], limits.lower[j], j + 1));
        }
      }
      if (k == 0) continue;
      const double dt = p[k].time - p[k - 1].time;
      if (!(dt > 0)) {
        report(Format("segment %.0f: point times do not increase at %.6f%.0f%.0f%d", i, p[k].time,
                      0, 0));
        continue;
      }
      for (int j = 0; j < 6; ++j) {
        const double v0 = p[k - 1].velocity[j], v1 = p[k].velocity[j];
        const double a = (v1 - v0) / dt;
        if (std::abs(a) > slack(limits.max_accel[j])) {
          report(Format("segment %.0f: acceleration %.6f rad/s^2 over the limit %.6f on joint %d",
                        i, a, limits.max_accel[j], j + 1));
        }
        // Constant acceleration: the position moves by the mean velocity times dt.
        const double expected = p[k - 1].q[j] + 0.5 * (v0 + v1) * dt;
        if (std::abs(p[k].q[j] - expected) > 1e-9 * (1 + std::abs(p[k].q[j]))) {
          report(Format("segment %.0f: point at %.6f is %.3g rad off its piece on joint %d", i,
                        p[k].time, p[k].q[j] - expected, j + 1));
        }
        // The extreme position inside the piece, where the velocity crosses zero.
        if (v0 * v1 < 0) {
          const double tz = -v0 / a;
          const double qz = p[k - 1].q[j] + v0 * tz + 0.5 * a * tz * tz;
          if (qz < limits.lower[j] - 1e-9 || qz > limits.upper[j] + 1e-9) {
            report(
                Format("segment %.0f: turns at q=%.6f outside the limits (lower %.4f) on "
                       "joint %d",
                       i, qz, limits.lower[j], j + 1));
          }
        }
      }
    }
  }
  return problems;
}

std::vector<JointSample> SampleAll(const std::vector<Segment>& segments, double rate_hz) {
  std::vector<JointSample> all;
  for (const Segment& s : segments) {
    for (JointSample& js : OwnSample(s, rate_hz)) {
      if (!all.empty() && std::abs(js.time - all.back().time) < 1e-9) continue;
      all.push_back(js);
    }
  }
  return all;
}

std::vector<std::string> CheckLimits(const JointLimits& limits,
                                     const std::vector<JointSample>& samples, int max_problems) {
  std::vector<std::string> problems;
  auto report = [&](std::string p) {
    if (static_cast<int>(problems.size()) < max_problems) problems.push_back(std::move(p));
  };
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const JointSample& s = samples[i];
    for (int j = 0; j < 6; ++j) {
      if (s.q[j] < limits.lower[j] - 1e-9 || s.q[j] > limits.upper[j] + 1e-9) {
        report(Format("t=%.4f: q=%.6f outside [%.4f, upper] on joint %d", s.time, s.q[j],
                      limits.lower[j], j + 1));
      }
    }
    if (i == 0) continue;
    const JointSample& p = samples[i - 1];
    const double dt = s.time - p.time;
    if (!(dt > 0)) {
      report(Format("t=%.6f: time does not increase (previous %.6f)%.0f%d", s.time, p.time, 0, 0));
      continue;
    }
    for (int j = 0; j < 6; ++j) {
      const double v = (s.q[j] - p.q[j]) / dt;
      if (std::abs(v) > limits.max_speed[j] * (1 + 1e-6) + 1e-9) {
        report(Format("t=%.4f: speed %.6f rad/s over the limit %.6f on joint %d", s.time, v,
                      limits.max_speed[j], j + 1));
      }
      if (i + 1 < samples.size()) {
        const JointSample& n = samples[i + 1];
        const double dt2 = n.time - s.time;
        if (!(dt2 > 0)) continue;
        const double v2 = (n.q[j] - s.q[j]) / dt2;
        const double a = 2 * (v2 - v) / (n.time - p.time);
        if (std::abs(a) > limits.max_accel[j] * (1 + 1e-6) + 1e-9) {
          report(Format("t=%.4f: acceleration %.6f rad/s^2 over the limit %.6f on joint %d", s.time,
                        a, limits.max_accel[j], j + 1));
        }
      }
    }
  }
  return problems;
}

std::vector<std::string> CheckContinuity(const std::vector<Segment>& segments, int max_problems) {
  std::vector<std::string> problems;
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    const Segment& a = segments[i];
    const Segment& b = segments[i + 1];
    const double end = a.start_time + a.Duration();
    if (std::abs(end - b.start_time) > 1e-9) {
      problems.push_back(Format("segment %.0f ends at %.6f but the next starts at %.6f%d", i, end,
                                b.start_time, 0));
    }
    const Joints qa = EndPosition(a), qb = StartPosition(b);
    const Joints va = EndVelocity(a), vb = StartVelocity(b);
    for (int j = 0; j < 6; ++j) {
      if (std::abs(qa[j] - qb[j]) > 1e-9) {
        problems.push_back(Format("segment %.0f ends at q=%.6f, the next starts at %.6f (joint %d)",
                                  i, qa[j], qb[j], j + 1));
      }
      if (std::abs(va[j] - vb[j]) > 1e-9) {
        problems.push_back(
            Format("segment %.0f ends at %.6f rad/s, the next starts at %.6f "
                   "(joint %d)",
                   i, va[j], vb[j], j + 1));
      }
    }
    if (static_cast<int>(problems.size()) >= max_problems) break;
  }
  return problems;
}

std::vector<std::string> CheckCollisions(const Cell& cell, const Scene& scene,
                                         const MoveRequest& request,
                                         const std::vector<Segment>& segments, int max_problems) {
  const auto& size = request.box_size;
  const double h = size[2];
  std::vector<Solid> fixed;  // always present
  fixed.push_back(
      ObstacleBox("floor", Translated(Eigen::Isometry3d::Identity(), {0, 0, -1}), {50, 50, 2}));
  const double deck = cell.bin.translation().z();
  const double sx = scene.bin_size[0], sy = scene.bin_size[1];
  if (deck > 0) {
    const double t = cell.bin_walls ? 0.02 : 0;
    fixed.push_back(ObstacleBox("deck", Translated(cell.bin, {sx / 2, sy / 2, -deck / 2}),
                                {sx + 2 * t, sy + 2 * t, deck}));
  }
  if (cell.bin_walls) {
    const double t = 0.02, wh = cell.wall_height;
    fixed.push_back(
        ObstacleBox("wall", Translated(cell.bin, {sx / 2, -t / 2, wh / 2}), {sx + 2 * t, t, wh}));
    fixed.push_back(ObstacleBox("wall", Translated(cell.bin, {sx / 2, sy + t / 2, wh / 2}),
                                {sx + 2 * t, t, wh}));
    fixed.push_back(
        ObstacleBox("wall", Translated(cell.bin, {-t / 2, sy / 2, wh / 2}), {t, sy, wh}));
    fixed.push_back(
        ObstacleBox("wall", Translated(cell.bin, {sx + t / 2, sy / 2, wh / 2}), {t, sy, wh}));
  }
  for (std::size_t i = 0; i < scene.placed.size(); ++i) {
    const SceneBox& b = scene.placed[i];
    if (request.from && std::abs(request.from->x - b.pose.x) < 1e-3 &&
        std::abs(request.from->y - b.pose.y) < 1e-3 &&
        std::abs(request.from->z - b.pose.z) < 1e-3) {
      continue;
    }
    fixed.push_back(ObstacleBox("placed box " + std::to_string(i), BinBox(cell, b.pose, b.size[2]),
                                {b.size[0], b.size[1], b.size[2]}));
  }
  std::vector<Solid> before;  // until the box is first carried
  if (!request.from) {        // the pick frame's z may point either way: world z is up
    const Eigen::Vector3d top = cell.pick.translation();
    Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
    at.linear() = Eigen::AngleAxisd(std::atan2(cell.pick.linear()(1, 0), cell.pick.linear()(0, 0)),
                                    Eigen::Vector3d::UnitZ())
                      .matrix();
    at.translation() = top;
    before.push_back(
        ObstacleBox("waiting box", Translated(at, {0, 0, -h / 2}), {size[0], size[1], h}));
    const double belt = top.z() - h;
    if (belt > 0) {
      fixed.push_back(
          ObstacleBox("conveyor", Translated(at, {0, 0, -h - belt / 2}), {1.6, 0.8, belt}));
    }
  }
  const std::vector<Solid> after = {
      ObstacleBox("released box", BinBox(cell, request.to, h), {size[0], size[1], h})};
  const double target_base = (cell.bin * Eigen::Vector3d(0, 0, request.to.z)).z();

  int first_carry = -1, last_carry = -1;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (segments[i].carrying) {
      if (first_carry < 0) first_carry = static_cast<int>(i);
      last_carry = static_cast<int>(i);
    }
  }
  std::vector<std::string> problems;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& seg = segments[i];
    const int index = static_cast<int>(i);
    std::vector<const Solid*> obstacles;
    for (const Solid& s : fixed) obstacles.push_back(&s);
    if (first_carry < 0 || index < first_carry) {
      for (const Solid& s : before) obstacles.push_back(&s);
    }
    if (last_carry >= 0 && index > last_carry) {
      for (const Solid& s : after) obstacles.push_back(&s);
    }
    std::optional<std::array<double, 3>> carried;
    if (seg.carrying) carried = size;
    for (const JointSample& js : OwnSample(seg, cell.rate_hz)) {
      const std::vector<Solid> arm = Arm(cell, js.q, carried);
      std::string hit;
      for (const Solid& part : arm) {
        for (const Solid* o : obstacles) {
          if (part.name == "base" && o->name == "floor") continue;
          if (part.name == "carried box" && seg.stage == Stage::kPlace &&
              o->top_z <= target_base + 0.005) {
            continue;
          }
          if (Collide(part, *o)) {
            hit = part.name + " vs " + o->name;
            break;
          }
        }
        if (!hit.empty()) break;
      }
      if (hit.empty() && carried) {
        for (const Solid& part : arm) {
          if (part.name != "base" && part.name != "shoulder" && part.name != "upper arm") continue;
          if (Collide(arm.back(), part)) hit = "carried box vs " + part.name;
        }
      }
      if (!hit.empty()) {
        problems.push_back(std::string(StageName(seg.stage)) + " t=" + std::to_string(js.time) +
                           ": " + hit);
        if (static_cast<int>(problems.size()) >= max_problems) return problems;
        break;  // one problem per segment is enough
      }
    }
  }
  return problems;
}

std::vector<std::string> CheckMove(const Cell& cell, const Scene& scene, const MoveRequest& request,
                                   const std::vector<Segment>& segments) {
  std::vector<std::string> problems;
  if (segments.empty()) return {"no segments"};
  const Joints first = StartPosition(segments.front());
  for (int j = 0; j < 6; ++j) {
    if (std::abs(first[j] - request.start[j]) > 1e-9) {
      problems.push_back("the first segment does not start at the request's start");
      break;
    }
  }
  // A move starts and ends at rest (the cell may wait between moves: the FRM's observation).
  const Joints v0 = StartVelocity(segments.front()), v1 = EndVelocity(segments.back());
  for (int j = 0; j < 6; ++j) {
    if (v0[j] != 0 || v1[j] != 0) {
      problems.push_back("the move does not start and end at rest");
      break;
    }
  }
  for (auto& p : CheckPoints(cell.limits, segments)) problems.push_back("points: " + p);
  if (std::abs(segments.front().start_time - request.start_time) > 1e-9) {
    problems.push_back("the first segment does not start at the request's start time");
  }
  for (auto& p : CheckContinuity(segments)) problems.push_back("continuity: " + p);
  for (auto& p : CheckLimits(cell.limits, SampleAll(segments, cell.rate_hz))) {
    problems.push_back("limits: " + p);
  }
  for (auto& p : CheckCollisions(cell, scene, request, segments)) {
    problems.push_back("collision: " + p);
  }
  return problems;
}

}  // namespace jp::exec::testing
