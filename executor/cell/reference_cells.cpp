#include "executor/cell/reference_cells.h"

#include <cmath>

namespace jp::exec {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double Deg(double degrees) { return degrees * kPi / 180; }

Joints Degrees(const Joints& degrees) {
  Joints radians{};
  for (int i = 0; i < 6; ++i) radians[i] = Deg(degrees[i]);
  return radians;
}

// KUKA's axis conventions in the paper's frame (both arms): A2 = 0 is the upper arm horizontal
// (theta_2 = A2 + 90 deg), A1, A4 and A6 turn the other way round (KUKA's A1 turns about -z).
constexpr Joints kKukaOffsets{0, -kPi / 2, 0, 0, 0, 0};
constexpr std::array<int, 6> kKukaSigns{-1, 1, 1, -1, 1, -1};

// Data sheets give no accelerations. Assumed: full speed reached in 0.4 s on the main axes
// (A1-A3, which carry the arm and a 120-150 kg payload) and in 0.25 s on the wrist (A4-A6) --
// of the order industrial arms of this class show in cycle-time simulations, not a
// manufacturer's figure.
constexpr double kMainAxisRampSeconds = 0.4;
constexpr double kWristRampSeconds = 0.25;

JointLimits Limits(const Joints& lower_deg, const Joints& upper_deg, const Joints& speed_deg) {
  JointLimits limits;
  limits.lower = Degrees(lower_deg);
  limits.upper = Degrees(upper_deg);
  limits.max_speed = Degrees(speed_deg);
  for (int i = 0; i < 6; ++i) {
    limits.max_accel[i] = limits.max_speed[i] / (i < 3 ? kMainAxisRampSeconds : kWristRampSeconds);
  }
  return limits;
}

// The fixed layout, the same for both arms.
void PlaceInLayout(Cell& cell) {
  cell.base = Eigen::Isometry3d::Identity();  // robot base at the world origin
  // Suction gripper: cup face 0.25 m out along the flange's z axis, no rotation.
  cell.tool = Eigen::Isometry3d::Identity();
  cell.tool.translation() = Eigen::Vector3d(0, 0, 0.25);
  // Conveyor: the box's top-face centre at (0, -1.6, 0.9); the frame's z points down into the
  // box (the cup's approach), its x is the box's x (world x, the conveyor's direction).
  cell.pick = Eigen::Isometry3d::Identity();
  cell.pick.translation() = Eigen::Vector3d(0, -1.6, 0.9);
  cell.pick.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).matrix();
  // EUR pallet, deck top at z 0.15, centred at (1.5, 0): its 1.2 m side along world y (facing
  // the robot, which keeps the far corners within reach of the 2.5 m arm). The plan's x runs
  // along world +y, its y along world -x (away from the far edge), z up; the origin is the
  // far right corner seen from the robot, so a plan filled from its origin builds from the far
  // edge towards the robot.
  cell.bin = Eigen::Isometry3d::Identity();
  cell.bin.translation() = Eigen::Vector3d(1.5 + kEurPalletWidth / 2, -kEurPalletLength / 2, 0.15);
  cell.bin.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).matrix();
  cell.bin_walls = false;
  cell.approach_height = 0.15;
  cell.safe_height = 0.3;
  cell.rate_hz = 250;
  // A1 half-way between conveyor (A1 = 90 deg) and pallet (0), upper arm vertical, forearm
  // horizontal, tool pointing down: within both arms' limits and away from the wrist singularity.
  cell.home = Degrees({45, -90, 90, 0, 90, 0});
}

}  // namespace

// KUKA KR 120 R2500 pro (KR QUANTEC pro). OPW parameters, offsets, signs and joint limits as the
// issue gives them (the ROS-Industrial kuka_experimental URDF has the same limits). Axis speeds:
// KUKA, "KR QUANTEC pro" data sheet: A1 136, A2 130, A3 120, A4 292, A5 258, A6 284 deg/s.
Cell KukaKr120R2500Pro() {
  Cell cell;
  cell.name = "kr120r2500pro";
  cell.kinematics = OpwParams{0.35, 0.041, 0, 0.675, 1.15, 1.0, 0.215, kKukaOffsets, kKukaSigns};
  cell.limits = Limits({-185, -155, -130, -350, -130, -350}, {185, 35, 154, 350, 130, 350},
                       {136, 130, 120, 292, 258, 284});
  PlaceInLayout(cell);
  return cell;
}

// KUKA KR 150 R3100-2 (KR QUANTEC). OPW parameters as the issue gives them, KUKA's offsets and
// signs. Joint limits and axis speeds: KUKA, "KR QUANTEC" data sheet (KR 150 R3100-2), as also
// transcribed in ROS-Industrial kuka_experimental (kuka_kr150_support/urdf/
// kr150r3100_2_macro.xacro): A1 +-185 deg at 105 deg/s, A2 -140..-5 at 107, A3 -120..168 at
// 114, A4 +-350 at 190, A5 +-125 at 180, A6 +-350 at 260.
Cell KukaKr150R3100_2() {
  Cell cell;
  cell.name = "kr150r3100-2";
  cell.kinematics = OpwParams{0.33, -0.115, 0, 0.645, 1.35, 1.42, 0.215, kKukaOffsets, kKukaSigns};
  cell.limits = Limits({-185, -140, -120, -350, -125, -350}, {185, -5, 168, 350, 125, 350},
                       {105, 107, 114, 190, 180, 260});
  PlaceInLayout(cell);
  return cell;
}

std::vector<std::string> ReferenceCellNames() { return {"kr120r2500pro", "kr150r3100-2"}; }

std::optional<Cell> ReferenceCell(const std::string& name) {
  if (name == "kr120r2500pro") return KukaKr120R2500Pro();
  if (name == "kr150r3100-2") return KukaKr150R3100_2();
  return std::nullopt;
}

}  // namespace jp::exec
