// A joint-space trajectory segment, in one of two forms (docs/executor.md, "Trajectories"):
// - rest to rest (stream format 1): knots joined by synchronised trapezoidal velocity profiles,
//   stopping at every knot (every joint starts and stops together on each edge, so the path in
//   joint space is the straight line between knots); the stream sends knots and edge timings.
// - blended (format 2): breakpoints with time, position and velocity, constant acceleration
//   between consecutive ones (piecewise quadratic, continuous in position and velocity). Blend()
//   makes them by linear segments with parabolic blends (LSPB) through via knots, so the arm
//   passes near the knots without stopping; Cut() splits such a path into consecutive segments
//   (one per stage) that join with matching position and velocity.
// Sample() expands either at the controller rate.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "executor/cell/cell.h"

namespace jp::exec {

// The pick-place stages (MoveIt Task Constructor's shape), plus the FRM's regrasp of a placed box.
enum class Stage {
  kPick,
  kLift,
  kTransfer,
  kApproach,
  kPlace,
  kRelease,
  kRetreat,
  kRegrasp,
  kHome
};
const char* StageName(Stage s);  // "pick", "lift", ...

// A breakpoint of a blended segment: time since the segment's start, position, velocity.
struct MotionPoint {
  double time = 0;
  Joints q{}, velocity{};
};

struct Segment {
  Stage stage = Stage::kTransfer;
  double start_time = 0;      // s since the execution began
  std::vector<Joints> knots;  // >= 1; a single knot is a dwell of `durations` = {dwell}
  // Per edge (knots.size() - 1 of them; one for a dwell): its duration and the acceleration
  // time at each end (0 < accel <= duration / 2), shared by all joints.
  std::vector<double> durations;
  std::vector<double> accel_times;
  bool carrying = false;  // the gripper holds the box during this segment
  // Blended segments only (then durations and accel_times are empty and knots holds the via
  // knots the blends pass near, for information): >= 2 points, the first at time 0, times
  // increasing; the acceleration between points i and i + 1 is (v_i+1 - v_i) / (t_i+1 - t_i).
  std::vector<MotionPoint> points;
  bool Blended() const { return !points.empty(); }
  double Duration() const;
};

// The configuration at time t (s since the segment's start, clamped to [0, Duration()]).
Joints Evaluate(const Segment& s, double t);
// The joint velocities at t (rad/s; 0 at the ends of a rest-to-rest segment).
Joints Velocity(const Segment& s, double t);

struct JointSample {
  double time = 0;  // s since the execution began
  Joints q{};
};
// Samples at 1 / rate_hz from the segment's start (the last sample lands on its end).
std::vector<JointSample> Sample(const Segment& s, double rate_hz);

// The fastest synchronised trapezoid from a to b within the limits: duration and accel time.
struct EdgeTiming {
  double duration = 0;
  double accel_time = 0;
};
EdgeTiming TimeEdge(const JointLimits& limits, const Joints& a, const Joints& b);

// A segment through `knots`, each edge timed by TimeEdge.
Segment TimeParameterise(Stage stage, const JointLimits& limits, std::vector<Joints> knots,
                         double start_time, bool carrying);

// LSPB through via knots, from rest at the first to rest at the last: on edge i (knots i-1 to
// i) every joint moves at the constant velocity (q_i - q_i-1) / T_i, and around knot k a blend
// of duration b_k changes the velocity at constant acceleration (the trajectory passes within
// |dv| b_k / 8 of the knot, joint by joint, instead of stopping there). T_i is at least the
// slowest joint's time at full speed; b_k the slowest joint's time to change its velocity at
// full acceleration; the blends must fit (b_k-1 / 2 + b_k / 2 <= T_k), else T_k grows (and
// later shrinks back as far as the blends still fit: trajectory.cpp).
struct BlendedPath {
  std::vector<MotionPoint> points;  // as Segment::points, from time 0
  std::vector<double> knot_times;   // each knot's nominal time: the middle of its blend
  double Duration() const { return points.empty() ? 0 : points.back().time; }
};
// nullopt when the knots do not move (all equal) or the timing does not settle (then the
// caller keeps rest-to-rest edges). Consecutive equal knots are merged.
std::optional<BlendedPath> Blend(const JointLimits& limits, const std::vector<Joints>& knots);
// The part of `path` from `from` to `to` (s on the path's clock) as a blended segment starting
// at start_time; `via` are the knots it passes (informational).
Segment Cut(const BlendedPath& path, double from, double to, Stage stage, double start_time,
            bool carrying, std::vector<Joints> via);

// A single-knot segment holding q for `seconds` (vacuum on/off).
Segment Dwell(Stage stage, const Joints& q, double seconds, double start_time, bool carrying);

}  // namespace jp::exec
