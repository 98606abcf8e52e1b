// The cell document: round trip through exec::Cell, reference cells with overrides, and one
// pointer per invalid field.
#include "api/cell_json.h"

#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "executor/cell/reference_cells.h"

namespace jp::api {
namespace {

using nlohmann::json;

constexpr double kDeg = std::numbers::pi / 180;

bool HasPointer(const ValidationErrors& errors, const std::string& pointer) {
  for (const FieldError& e : errors.errors) {
    if (e.pointer == pointer) return true;
  }
  return false;
}

void ExpectSameCell(const exec::Cell& a, const exec::Cell& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_TRUE(a.base.isApprox(b.base, 1e-9));
  EXPECT_TRUE(a.tool.isApprox(b.tool, 1e-9));
  EXPECT_TRUE(a.pick.isApprox(b.pick, 1e-9));
  EXPECT_TRUE(a.bin.isApprox(b.bin, 1e-9));
  EXPECT_NEAR(a.kinematics.a1, b.kinematics.a1, 1e-12);
  EXPECT_NEAR(a.kinematics.a2, b.kinematics.a2, 1e-12);
  EXPECT_NEAR(a.kinematics.c4, b.kinematics.c4, 1e-12);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(a.kinematics.signs[i], b.kinematics.signs[i]);
    EXPECT_NEAR(a.kinematics.offsets[i], b.kinematics.offsets[i], 1e-10);
    EXPECT_NEAR(a.limits.lower[i], b.limits.lower[i], 1e-10);
    EXPECT_NEAR(a.limits.upper[i], b.limits.upper[i], 1e-10);
    EXPECT_NEAR(a.limits.max_speed[i], b.limits.max_speed[i], 1e-10);
    EXPECT_NEAR(a.limits.max_accel[i], b.limits.max_accel[i], 1e-10);
    EXPECT_NEAR(a.home[i], b.home[i], 1e-10);
  }
  EXPECT_EQ(a.bin_walls, b.bin_walls);
  EXPECT_DOUBLE_EQ(a.approach_height, b.approach_height);
  EXPECT_DOUBLE_EQ(a.safe_height, b.safe_height);
  EXPECT_DOUBLE_EQ(a.rate_hz, b.rate_hz);
  EXPECT_NEAR(a.error_model.sigma_yaw, b.error_model.sigma_yaw, 1e-10);
  EXPECT_NEAR(a.error_model.bias_y, b.error_model.bias_y, 1e-12);
  EXPECT_NEAR(a.error_model.drift_x, b.error_model.drift_x, 1e-12);
}

TEST(CellJsonTest, ReferenceCellsRoundTrip) {
  for (const std::string& name : exec::ReferenceCellNames()) {
    const exec::Cell cell = *exec::ReferenceCell(name);
    ValidationErrors errors;
    std::optional<exec::Cell> back = ParseCell(CellToJson(cell).dump(), &errors);
    ASSERT_TRUE(back) << name << ": " << errors.Summary();
    ExpectSameCell(cell, *back);
  }
}

TEST(CellJsonTest, TheDocumentIsInMetresAndDegrees) {
  const json doc = json::parse(CellToJson(exec::KukaKr120R2500Pro()).dump());
  EXPECT_EQ(doc["version"], 1);
  // The issue's KR 120 R2500 pro: a1 0.35 m, offsets [0, -90, 0, 0, 0, 0] degrees, A2 -155..35.
  EXPECT_DOUBLE_EQ(doc["kinematics"]["a1"].get<double>(), 0.35);
  EXPECT_DOUBLE_EQ(doc["kinematics"]["offsets_deg"][1].get<double>(), -90);
  EXPECT_DOUBLE_EQ(doc["limits"]["lower_deg"][1].get<double>(), -155);
  EXPECT_DOUBLE_EQ(doc["limits"]["upper_deg"][1].get<double>(), 35);
  EXPECT_EQ(doc["rate_hz"], 250);
  EXPECT_DOUBLE_EQ(doc["error_model"]["sigma_x"].get<double>(), 0.003);
  EXPECT_DOUBLE_EQ(doc["error_model"]["sigma_yaw_deg"].get<double>(), 1.5);
}

TEST(CellJsonTest, AReferenceWithOverrides) {
  ValidationErrors errors;
  std::optional<exec::Cell> cell = ParseCell(
      R"({"reference": "kr150r3100-2", "name": "line 3",
          "bin": {"position": [1.4, 0.1, 0.2], "rpy_deg": [0, 0, 90]},
          "rate_hz": 500, "error_model": {"sigma_x": 0.001}})",
      &errors);
  ASSERT_TRUE(cell) << errors.Summary();
  const exec::Cell ref = exec::KukaKr150R3100_2();
  EXPECT_EQ(cell->name, "line 3");
  EXPECT_NEAR(cell->kinematics.c3, 1.42, 1e-12);  // kept from the reference
  EXPECT_TRUE(cell->pick.isApprox(ref.pick));
  EXPECT_TRUE(cell->bin.translation().isApprox(Eigen::Vector3d(1.4, 0.1, 0.2)));
  EXPECT_NEAR(Eigen::AngleAxisd(cell->bin.linear()).angle(), 90 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(cell->rate_hz, 500);
  EXPECT_DOUBLE_EQ(cell->error_model.sigma_x, 0.001);
  EXPECT_DOUBLE_EQ(cell->error_model.sigma_y, ref.error_model.sigma_y);
}

TEST(CellJsonTest, AFullDocumentNeedsItsBlocks) {
  ValidationErrors errors;
  EXPECT_FALSE(ParseCell(R"({"version": 1, "kinematics": {"a1": 0.3}})", &errors));
  for (const char* p :
       {"/kinematics/a2", "/kinematics/c4", "/limits", "/pick", "/bin", "/home_deg"}) {
    EXPECT_TRUE(HasPointer(errors, p)) << p << " in " << errors.Summary();
  }
  EXPECT_FALSE(HasPointer(errors, "/kinematics/a1"));
  EXPECT_FALSE(HasPointer(errors, "/base"));  // optional: the world origin
}

TEST(CellJsonTest, EveryBadFieldIsNamed) {
  ValidationErrors errors;
  EXPECT_FALSE(ParseCell(
      R"({"version": 2, "reference": "kr120r2500pro",
          "kinematics": {"c2": 0, "signs": [1, 1, 1, 1, 1, 2]},
          "limits": {"max_speed_deg_s": [100, 100, 100, 100, 100, 0]},
          "bin": {"position": [1, 2]}, "rate_hz": 5, "approach_height": -1,
          "home_deg": [0, 0, 0, 0, 0, 1000], "error_model": {"sigma_yaw_deg": 45}})",
      &errors));
  for (const char* p :
       {"/version", "/kinematics/c2", "/kinematics/signs/5", "/bin/position", "/rate_hz",
        "/approach_height", "/home_deg/5", "/error_model/sigma_yaw_deg"}) {
    EXPECT_TRUE(HasPointer(errors, p)) << p << " in " << errors.Summary();
  }
}

TEST(CellJsonTest, CrossFieldChecksNameTheirField) {
  ValidationErrors errors;
  EXPECT_FALSE(ParseCell(R"({"reference": "kr120r2500pro",
      "limits": {"max_accel_deg_s2": [0, 100, 100, 100, 100, 100]},
      "bin": {"walls": true}, "home_deg": [0, 60, 90, 0, 0, 0]})",
                         &errors));
  EXPECT_TRUE(HasPointer(errors, "/limits/max_accel_deg_s2/0")) << errors.Summary();
  EXPECT_TRUE(HasPointer(errors, "/bin/wall_height")) << errors.Summary();
  EXPECT_TRUE(HasPointer(errors, "/home_deg/1")) << errors.Summary();  // A2 stops at 35 degrees
}

TEST(CellJsonTest, UnknownReferenceListsTheNames) {
  ValidationErrors errors;
  EXPECT_FALSE(ParseCell(R"({"reference": "kr6"})", &errors));
  ASSERT_EQ(errors.errors.size(), 1u);
  EXPECT_EQ(errors.errors[0].pointer, "/reference");
  EXPECT_NE(errors.errors[0].message.find("kr120r2500pro"), std::string::npos);
}

TEST(CellJsonTest, SyntaxAndSize) {
  ValidationErrors errors;
  EXPECT_FALSE(ParseCell("{", &errors));
  EXPECT_TRUE(errors.syntax);
  EXPECT_FALSE(ParseCell(std::string(kCellBounds.max_document_bytes + 1, ' '), &errors));
  EXPECT_FALSE(errors.errors.empty());
}

}  // namespace
}  // namespace jp::api
