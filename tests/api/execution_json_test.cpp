// Execution events and summaries as JSON lines, segments read back and expanded to samples.
#include "api/execution_json.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "executor/cell/reference_cells.h"

namespace jp::api {
namespace {

using nlohmann::json;

constexpr double kDeg = std::numbers::pi / 180;

exec::Segment ASegment() {
  const exec::Cell cell = exec::KukaKr120R2500Pro();
  exec::Joints a = cell.home, b = cell.home, c = cell.home;
  b[0] += 20 * kDeg;
  c[0] += 30 * kDeg;
  c[2] -= 10 * kDeg;
  return exec::TimeParameterise(exec::Stage::kTransfer, cell.limits, {a, b, c}, 3.5, true);
}

TEST(ExecutionJsonTest, ASegmentEventCarriesKnotsInDegreesAndTimes) {
  exec::ExecutionEvent e;
  e.type = exec::EventType::kSegment;
  e.bin = 0;
  e.step = 2;
  e.attempt = 1;
  e.item = 0;
  e.unit = 3;
  e.segment = ASegment();
  const json line = json::parse(ExecutionEventToJson(e, nullptr).dump());
  EXPECT_EQ(line["type"], "segment");
  EXPECT_EQ(line["step"], 2);
  EXPECT_EQ(line["attempt"], 1);
  EXPECT_EQ(line["unit"], 3);
  EXPECT_FALSE(line.contains("sku"));
  const json& s = line["segment"];
  EXPECT_EQ(s["stage"], "transfer");
  EXPECT_EQ(s["carrying"], true);
  EXPECT_DOUBLE_EQ(s["start_time"].get<double>(), 3.5);
  ASSERT_EQ(s["knots_deg"].size(), 3u);
  EXPECT_NEAR(s["knots_deg"][1][0].get<double>() - s["knots_deg"][0][0].get<double>(), 20, 1e-6);
  EXPECT_EQ(s["durations"].size(), 2u);
  EXPECT_NEAR(s["duration"].get<double>(), e.segment->Duration(), 1e-9);
}

TEST(ExecutionJsonTest, SegmentsReadBackAndSampleLikeTheExecutors) {
  const exec::Segment original = ASegment();
  exec::ExecutionEvent e;
  e.type = exec::EventType::kSegment;
  e.segment = original;
  const json line = json::parse(ExecutionEventToJson(e, nullptr).dump());
  std::optional<exec::Segment> back = ParseSegmentJson(line["segment"]);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->stage, original.stage);
  EXPECT_EQ(back->knots.size(), original.knots.size());
  const std::vector<exec::JointSample> a = exec::Sample(original, 250);
  const std::vector<exec::JointSample> b = exec::Sample(*back, 250);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].time, b[i].time, 1e-8);
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(a[i].q[j], b[i].q[j], 1e-8);
  }
  const json sampled = json::parse(SegmentWithSamples(*back, 250).dump());
  EXPECT_FALSE(sampled.contains("knots_deg"));
  EXPECT_EQ(sampled["rate_hz"], 250);
  ASSERT_EQ(sampled["samples"].size(), a.size());
  EXPECT_NEAR(sampled["samples"][0]["t"].get<double>(), 3.5, 1e-9);
  EXPECT_NEAR(sampled["samples"].back()["t"].get<double>(), 3.5 + original.Duration(), 1e-6);
  EXPECT_NEAR(sampled["samples"][0]["q_deg"][0].get<double>(), original.knots[0][0] / kDeg, 1e-6);
}

// A blended segment (format 2): points with velocities, read back exactly, sampled like the
// executor's; the rest-to-rest form says format 1.
TEST(ExecutionJsonTest, BlendedSegmentsCarryPointsWithVelocities) {
  const exec::Cell cell = exec::KukaKr120R2500Pro();
  exec::Joints a = cell.home, b = cell.home, c = cell.home;
  b[0] += 20 * kDeg;
  c[0] += 30 * kDeg;
  c[2] -= 10 * kDeg;
  const auto path = exec::Blend(cell.limits, {a, b, c});
  ASSERT_TRUE(path);
  const exec::Segment original =
      exec::Cut(*path, 0.1, path->Duration(), exec::Stage::kTransfer, 2.5, true, {a, b, c});
  exec::ExecutionEvent e;
  e.type = exec::EventType::kSegment;
  e.segment = original;
  const json line = json::parse(ExecutionEventToJson(e, nullptr).dump());
  const json& s = line["segment"];
  EXPECT_EQ(s["format"], 2);
  EXPECT_FALSE(s.contains("knots_deg"));
  ASSERT_EQ(s["points"].size(), original.points.size());
  EXPECT_EQ(s["points"][0]["t"], 0);
  EXPECT_NEAR(s["points"][0]["v_deg_s"][0].get<double>(), original.points[0].velocity[0] / kDeg,
              1e-9);
  EXPECT_GT(std::abs(s["points"][0]["v_deg_s"][0].get<double>()), 1);  // it starts moving
  std::optional<exec::Segment> back = ParseSegmentJson(s);
  ASSERT_TRUE(back);
  ASSERT_TRUE(back->Blended());
  EXPECT_NEAR(back->Duration(), original.Duration(), 1e-12);
  const auto x = exec::Sample(original, 250), y = exec::Sample(*back, 250);
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(x[i].q[j], y[i].q[j], 1e-12);
  }
  const json sampled = json::parse(SegmentWithSamples(*back, 250).dump());
  EXPECT_FALSE(sampled.contains("points"));
  EXPECT_EQ(sampled["samples"].size(), x.size());
  exec::ExecutionEvent rest;
  rest.type = exec::EventType::kSegment;
  rest.segment = ASegment();
  EXPECT_EQ(json::parse(ExecutionEventToJson(rest, nullptr).dump())["segment"]["format"], 1);
  // Times that do not increase, a point without velocities, an unknown format: refused.
  json bad = s;
  bad["points"][1]["t"] = 0;
  EXPECT_FALSE(ParseSegmentJson(bad));
  bad = s;
  bad["points"][1].erase("v_deg_s");
  EXPECT_FALSE(ParseSegmentJson(bad));
  bad = s;
  bad["format"] = 3;
  EXPECT_FALSE(ParseSegmentJson(bad));
}

TEST(ExecutionJsonTest, MalformedSegmentsAreRefused) {
  EXPECT_FALSE(ParseSegmentJson(json::parse(R"({"stage": "fly"})")));
  EXPECT_FALSE(ParseSegmentJson(json::parse(
      R"({"stage": "lift", "start_time": 0, "knots_deg": [[0,0,0,0,0,0],[1,0,0,0,0,0]],
          "durations": [], "accel_times": []})")));
  EXPECT_TRUE(ParseSegmentJson(json::parse(
      R"({"stage": "release", "start_time": 1, "knots_deg": [[0,0,0,0,0,0]],
          "durations": [0.2], "accel_times": [0.1]})")));
}

TEST(ExecutionJsonTest, PosesAssessmentsAndSkus) {
  ValidationErrors parse_errors;
  std::optional<Order> order = ParseOrder(
      R"({"bin": {"size": [100, 100, 100]}, "items": [{"sku": "BOX-7", "size": [10, 10, 10]}]})",
      &parse_errors);
  ASSERT_TRUE(order) << parse_errors.Summary();
  const Instance& instance = order->instance;
  exec::ExecutionEvent e;
  e.type = exec::EventType::kRetry;
  e.command = {0.1, 0.2, 0.3, 5 * kDeg};
  e.assessment.state = exec::PlacementState::kFaulty;
  e.assessment.score = 0.25;
  e.assessment.error = {0.004, -0.002, 1 * kDeg};
  const json line = json::parse(ExecutionEventToJson(e, &instance).dump());
  EXPECT_EQ(line["type"], "retry");
  EXPECT_EQ(line["sku"], "BOX-7");
  EXPECT_DOUBLE_EQ(line["command"]["yaw_deg"].get<double>(), 5);
  EXPECT_DOUBLE_EQ(line["command"]["z"].get<double>(), 0.3);
  EXPECT_EQ(line["assessment"]["state"], "faulty");
  EXPECT_DOUBLE_EQ(line["assessment"]["error"]["x"].get<double>(), 0.004);

  exec::ExecutionEvent warn;
  warn.type = exec::EventType::kWarning;
  warn.message = "no buffer";
  const json w = json::parse(ExecutionEventToJson(warn, nullptr).dump());
  EXPECT_FALSE(w.contains("bin"));
  EXPECT_EQ(w["message"], "no buffer");
}

TEST(ExecutionJsonTest, BoxPosesAreBoundedAndNamed) {
  ValidationErrors errors;
  std::optional<exec::BoxPose> p = ParseBoxPose(
      json::parse(R"({"x": 0.5, "y": -0.25, "z": 0.1, "yaw_deg": 90})"), "/pose", &errors);
  ASSERT_TRUE(p) << errors.Summary();
  EXPECT_DOUBLE_EQ(p->yaw, 90 * kDeg);
  EXPECT_FALSE(
      ParseBoxPose(json::parse(R"({"x": 500, "y": 0, "yaw_deg": "a"})"), "/pose", &errors));
  std::vector<std::string> pointers;
  for (const FieldError& e : errors.errors) pointers.push_back(e.pointer);
  EXPECT_EQ(pointers, (std::vector<std::string>{"/pose/x", "/pose/z", "/pose/yaw_deg"}));
}

TEST(ExecutionJsonTest, SummaryFields) {
  exec::ExecutionSummary s;
  s.placements = 10;
  s.rectifications = 2;
  s.final_offset = {0.001, -0.002, 0, 0.5 * kDeg};
  const json j = json::parse(ExecutionSummaryToJson(s).dump());
  EXPECT_EQ(j["placements"], 10);
  EXPECT_EQ(j["rectifications"], 2);
  EXPECT_DOUBLE_EQ(j["final_offset"]["yaw_deg"].get<double>(), 0.5);
  for (const char* key : {"attempts", "manual_interventions", "duration", "picks_per_hour",
                          "rrt_calls", "buffer_consumed"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

}  // namespace
}  // namespace jp::api
