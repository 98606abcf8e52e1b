// The cell document (README "Robot executor") <-> exec::Cell. Versioned ("version": 1); lengths
// in metres, angles in degrees (the model holds radians); poses as {"position": [x, y, z],
// "rpy_deg": [roll, pitch, yaw]} with R = Rz(yaw) Ry(pitch) Rx(roll). "reference" names a
// reference cell to start from; every other member present then overrides its value. Every
// field is bounded (kCellBounds, README "Limits"); errors name fields by JSON pointer.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/order_json.h"
#include "executor/cell/cell.h"

namespace jp::api {

// The documented bounds of a cell document (README "Limits", openapi.yaml).
struct CellBounds {
  double max_link_m = 10;         // |a1|, |a2|, |b|; c1..c4 in [0, this], c2, c3 > 0
  double max_position_m = 100;    // any pose component
  double max_angle_deg = 360;     // offsets, rpy, yaw bias
  double max_joint_deg = 720;     // limits and home
  double max_speed_deg_s = 3600;  // > 0
  double max_accel_deg_s2 = 36000;
  double max_height_m = 5;  // approach, safe and wall heights
  double min_rate_hz = 10, max_rate_hz = 1000;
  double max_dwell_s = 10;    // pick_seconds, release_seconds
  double max_sigma_m = 0.1;   // error model: sigma_x, sigma_y; |bias_x|, |bias_y|
  double max_sigma_deg = 30;  // sigma_yaw_deg, |bias_yaw_deg|
  double max_drift_m = 0.01;  // |drift_x| per placement
  std::size_t max_name_bytes = 128;
  std::size_t max_document_bytes = 64 * 1024;
};
inline constexpr CellBounds kCellBounds{};

// The whole document, every problem reported (errors is reset first). Without "reference",
// "kinematics", "limits", "pick", "bin" and "home_deg" are required; the rest default as
// exec::Cell does.
std::optional<exec::Cell> ParseCell(const nlohmann::json& document, ValidationErrors* errors);
std::optional<exec::Cell> ParseCell(std::string_view json_text, ValidationErrors* errors);
// Text overloads (nlohmann::json is implicitly constructible from strings): both parse text.
inline std::optional<exec::Cell> ParseCell(const std::string& json_text, ValidationErrors* errors) {
  return ParseCell(std::string_view(json_text), errors);
}
inline std::optional<exec::Cell> ParseCell(const char* json_text, ValidationErrors* errors) {
  return ParseCell(std::string_view(json_text), errors);
}

// The full document (no "reference"): ParseCell(CellToJson(c)) gives c back (angles to 1e-9
// degree).
nlohmann::ordered_json CellToJson(const exec::Cell& cell);

// Poses as the document writes them.
nlohmann::ordered_json PoseToJson(const Eigen::Isometry3d& pose);

}  // namespace jp::api
