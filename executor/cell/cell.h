// A robot cell as the executor sees it: plain data in SI units (metres, radians, seconds), poses
// as Eigen isometries. The JSON form (metres and degrees, versioned) is api/cell_json.*; the two
// reference cells are reference_cells.h. Frames: `world` is the cell's floor frame (z up); the
// robot's base frame, the plan's bin frame and the conveyor's pick frame are placed in it.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>

namespace jp::exec {

using Joints = std::array<double, 6>;  // radians (controller convention: offsets and signs below)

// Ortho-parallel basis with a spherical wrist (Brandstötter, Angerer, Hofbaur 2014), lengths in
// metres. A controller angle q_i maps to the paper's theta_i = signs[i] * q_i - offsets[i].
struct OpwParams {
  double a1 = 0, a2 = 0, b = 0, c1 = 0, c2 = 0, c3 = 0, c4 = 0;
  Joints offsets{};                            // radians
  std::array<int, 6> signs{1, 1, 1, 1, 1, 1};  // +1 or -1
};

struct JointLimits {
  Joints lower{}, upper{};  // radians, controller convention
  Joints max_speed{};       // rad/s, > 0
  Joints max_accel{};       // rad/s^2, > 0
};

// The simulated arm's placement error (Jampacker paper Eq. 1): per placement, a translation
// (eps_x, eps_y) then a rotation theta about the box's vertical axis, each Gaussian with the
// given sigma around bias + drift * (placements made so far) (drift along x only, as the
// headline benchmark states). Metres and radians, in the bin frame.
struct ErrorModel {
  double sigma_x = 0.003, sigma_y = 0.003, sigma_yaw = 0.026179938779914945;  // 3 mm, 1.5 deg
  double bias_x = 0.004, bias_y = -0.002, bias_yaw = 0.008726646259971648;    // 4, -2 mm, 0.5 deg
  double drift_x = 0.00005;                                                   // m per placement
};

struct Cell {
  static constexpr int kVersion = 1;
  int version = kVersion;
  std::string name;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // robot base frame in world
  OpwParams kinematics;
  JointLimits limits;
  // Flange -> suction cup face; the cup's z axis points out of the flange, so a top grasp has
  // the tool z axis pointing down (world -z).
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  // Where boxes are picked: the top-face centre of a box waiting on the conveyor (world); its x
  // axis is the box's x axis as it arrives.
  Eigen::Isometry3d pick = Eigen::Isometry3d::Identity();
  // The plan's bin frame in world: origin at the bin's back-left-bottom corner (the plan's
  // (0, 0, 0)), axes along the plan's x, y, z.
  Eigen::Isometry3d bin = Eigen::Isometry3d::Identity();
  bool bin_walls = false;        // true: a tote/carton with side walls (collision objects)
  double wall_height = 0;        // m above the bin floor, when bin_walls
  double approach_height = 0.1;  // m: the straight vertical approach/retreat above a placement
  double safe_height = 0.3;      // m above the highest obstacle for transfers (pick and bin side)
  double rate_hz = 250;          // controller rate (KUKA RSI: 250 Hz)
  double pick_seconds = 0.2, release_seconds = 0.2;  // vacuum on / off dwell
  Joints home{};                                     // start and end configuration
  ErrorModel error_model;
};

}  // namespace jp::exec
