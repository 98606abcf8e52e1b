// A cell for the motion tests that do not need the reference cells: the KUKA KR 120 R2500 pro's
// OPW parameters and limits as the issue gives them, round speed and acceleration limits, the
// issue's layout (base at the origin, pick at (0, -1.6, 0.9), EUR pallet top at z 0.15 centred
// at (1.5, 0, 0)).
#pragma once

#include <cmath>

#include "executor/cell/cell.h"

namespace jp::exec::testing {

inline Cell MotionTestCell() {
  const double deg = M_PI / 180;
  Cell c;
  c.name = "motion-test";
  c.kinematics = {
      0.35, 0.041, 0, 0.675, 1.15, 1.0, 0.215, {0, -90 * deg, 0, 0, 0, 0}, {-1, 1, 1, -1, 1, -1}};
  c.limits.lower = {-185 * deg, -155 * deg, -130 * deg, -350 * deg, -130 * deg, -350 * deg};
  c.limits.upper = {185 * deg, 35 * deg, 154 * deg, 350 * deg, 130 * deg, 350 * deg};
  c.limits.max_speed = {2.0, 2.0, 2.0, 5.0, 5.0, 6.0};
  c.limits.max_accel = {4.0, 4.0, 4.0, 10.0, 10.0, 12.0};
  c.tool.translation() = Eigen::Vector3d(0, 0, 0.2);
  c.pick.translation() = Eigen::Vector3d(0, -1.6, 0.9);
  c.bin.translation() = Eigen::Vector3d(0.9, -0.4, 0.15);  // the 1.2 x 0.8 deck's corner
  c.home = {0, -90 * deg, 90 * deg, 0, 90 * deg, 0};
  return c;
}

}  // namespace jp::exec::testing
