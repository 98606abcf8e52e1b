// An independent check of planned trajectories (test code; it shares no code with the planner
// beyond the lead's forward kinematics, which tests/executor/kinematics checks against KDL, and
// the closed form of rest-to-rest trapezoids, Evaluate, which trajectory_test.cpp checks;
// blended segments are read from their points by its own code).
// Samples every segment at the controller rate (blended segments evaluated from their points by
// its own code) and checks joint limits, speeds and accelerations by finite differences and,
// for blended segments, exactly from their points; continuity of position and velocity
// between consecutive segments; and collisions with its own FCL scene built from the Cell and
// Scene.
//
// Finite differences of a rest-to-rest trapezoid are weighted averages of the true speed and
// acceleration (first and second divided differences of a C1 piecewise-quadratic path), so they
// never exceed the limits the planner respected: the tolerance only covers rounding
// (relative 1e-6 plus 1e-9 rad/s or rad/s^2).
//
// Collision model (nominal, no padding): the arm's capsules with the radii documented in
// executor/motion/collision_world.h, the tool cylinder, the carried box under the cup face in
// carrying segments; obstacles are the floor, pallet deck or bin floor and walls, the placed
// boxes (minus one being regrasped), the conveyor and the waiting box (before the box is carried)
// and the released box (after), each shrunk by 1 mm per face so exact contact passes; in place
// segments the carried box is not tested against anything whose top is below its target base
// (plus 5 mm).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "executor/cell/cell.h"
#include "executor/motion/motion_planner.h"
#include "executor/motion/trajectory.h"

namespace jp::exec::testing {

// Every sample of `segments` at rate_hz, in time order (a sample shared by the end of one
// segment and the start of the next appears once).
std::vector<JointSample> SampleAll(const std::vector<Segment>& segments, double rate_hz);

// Problems found (empty: the check passes); at most `max_problems` are listed.
std::vector<std::string> CheckLimits(const JointLimits& limits,
                                     const std::vector<JointSample>& samples,
                                     int max_problems = 10);
// Blended segments' points (format 2) read on their own terms: times from 0 increasing,
// speeds within the limits at every point (the velocity is linear in between), the
// acceleration of every piece within the limits, each point where the previous one's piece
// puts it (constant acceleration), positions within the joint limits at the points and where a
// piece turns.
std::vector<std::string> CheckPoints(const JointLimits& limits,
                                     const std::vector<Segment>& segments, int max_problems = 10);
// The end of each segment equals the start of the next in position and velocity (0 at the
// ends of rest-to-rest segments), and the times follow on.
std::vector<std::string> CheckContinuity(const std::vector<Segment>& segments,
                                         int max_problems = 10);
// Collision check of one box's move (its segments) in the scene as it was before the move.
std::vector<std::string> CheckCollisions(const Cell& cell, const Scene& scene,
                                         const MoveRequest& request,
                                         const std::vector<Segment>& segments,
                                         int max_problems = 10);
// All of them for one move (the segments also continuous with `request.start`, starting and
// ending at rest).
std::vector<std::string> CheckMove(const Cell& cell, const Scene& scene, const MoveRequest& request,
                                   const std::vector<Segment>& segments);

}  // namespace jp::exec::testing
