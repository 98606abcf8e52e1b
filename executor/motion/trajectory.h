// A joint-space trajectory segment: knots joined by synchronised trapezoidal velocity profiles,
// rest to rest at every knot (every joint starts and stops together on each edge, so the path
// in joint space is the straight line between knots). The stream sends knots and edge timings;
// Sample() expands them at the controller rate.
#pragma once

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

struct Segment {
  Stage stage = Stage::kTransfer;
  double start_time = 0;      // s since the execution began
  std::vector<Joints> knots;  // >= 1; a single knot is a dwell of `durations` = {dwell}
  // Per edge (knots.size() - 1 of them; one for a dwell): its duration and the acceleration
  // time at each end (0 < accel <= duration / 2), shared by all joints.
  std::vector<double> durations;
  std::vector<double> accel_times;
  bool carrying = false;  // the gripper holds the box during this segment
  double Duration() const;
};

// The configuration at time t (s since the segment's start, clamped to [0, Duration()]).
Joints Evaluate(const Segment& s, double t);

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

// A single-knot segment holding q for `seconds` (vacuum on/off).
Segment Dwell(Stage stage, const Joints& q, double seconds, double start_time, bool carrying);

}  // namespace jp::exec
