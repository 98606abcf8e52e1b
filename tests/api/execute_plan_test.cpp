// ExecutePlan, the use case shared by `jampacker execute` and the workers: settings, the plan's
// buffer, bounds, and a run on a reference cell (fake motion and scripted observer for the
// wiring; the real planner and simulated cell once end to end).
#include "api/execute_plan.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "api/execution_json.h"
#include "api/pack_order.h"
#include "executor/cell/reference_cells.h"
#include "tests/executor/motion/trajectory_checker.h"

namespace jp::api {
namespace {

using nlohmann::json;

// Four cartons on the reference cells' EUR pallet (1200 x 800 mm).
std::string PalletOrder(const std::string& options = "{}") {
  return R"({"order_id": "PAL-1", "bin": {"size": [1200, 800, 1000]},
             "items": [{"sku": "CARTON", "size": [400, 300, 200], "quantity": 4}],
             "options": )" +
         options + "}";
}

std::string PlanOf(const std::string& order) {
  Result<std::string> plan = PackOrder(order, {});
  EXPECT_TRUE(plan.ok()) << plan.status().ToString();
  return plan.ok() ? *plan : "";
}

struct Recorder : exec::ExecutionSink {
  Status Emit(const exec::ExecutionEvent& e) override {
    types.push_back(exec::EventTypeName(e.type));
    return Status::Ok();
  }
  int Count(const std::string& type) const {
    return static_cast<int>(std::count(types.begin(), types.end(), type));
  }
  std::vector<std::string> types;
};

// One straight segment per move.
struct StraightMotion : exec::MotionPlanner {
  Result<exec::MovePlan> PlanMove(const exec::Cell& cell, const exec::Scene&,
                                  const exec::MoveRequest& r) override {
    ++calls;
    exec::MovePlan plan;
    exec::Joints end = r.start;
    end[0] += 0.01;
    plan.segments.push_back(exec::TimeParameterise(exec::Stage::kTransfer, cell.limits,
                                                   {r.start, end}, r.start_time, true));
    plan.end = end;
    return plan;
  }
  int calls = 0;
};

// Every box lands exactly where it was commanded.
struct PerfectCell : exec::PlacementObserver {
  Result<exec::BoxPose> Observe(const exec::AttemptContext& c) override {
    ++calls;
    return c.commanded.pose;
  }
  int calls = 0;
};

TEST(ExecuteSettingsTest, DefaultsAndEveryField) {
  ValidationErrors errors;
  std::optional<ExecutionSettings> s = ParseExecutionSettings(json::object(), &errors);
  ASSERT_TRUE(s) << errors.Summary();
  EXPECT_EQ(s->mode, exec::ExecutionMode::kSimulate);
  EXPECT_TRUE(s->frm.enabled);
  EXPECT_FALSE(s->frm.retry_negated_error);  // the defaults: docs/executor.md "FRM"
  EXPECT_EQ(s->frm.offset_estimate, exec::FrmParams::OffsetEstimate::kFiltered);
  EXPECT_EQ(s->seed, 1u);
  EXPECT_DOUBLE_EQ(s->observation_timeout_s, kDefaultObservationTimeoutS);

  s = ParseExecutionSettings(json::parse(R"({"mode": "live", "options": {"frm": {"window": 6,
      "max_retries": 2, "buffer": 0.08, "learn_yaw": false, "retry_negated_error": true,
      "offset_estimator": "window_mean", "offset_memory": 25}, "seed": 9,
      "observation_timeout_s": 5}})"),
                             &errors);
  ASSERT_TRUE(s) << errors.Summary();
  EXPECT_EQ(s->mode, exec::ExecutionMode::kLive);
  EXPECT_EQ(s->frm.window, 6);
  EXPECT_EQ(s->frm.max_retries, 2);
  EXPECT_TRUE(s->frm_buffer_given);
  EXPECT_FALSE(s->frm.learn_yaw);
  EXPECT_TRUE(s->frm.retry_negated_error);
  EXPECT_EQ(s->frm.offset_estimate, exec::FrmParams::OffsetEstimate::kWindowMean);
  EXPECT_EQ(s->frm.offset_memory, 25);
  EXPECT_EQ(s->seed, 9u);
  // Stored and read back as the job keeps it.
  std::optional<ExecutionSettings> back =
      ParseExecutionSettings(json::parse(ExecutionSettingsToJson(*s).dump()), &errors);
  ASSERT_TRUE(back) << errors.Summary();
  EXPECT_EQ(back->frm.window, 6);
  EXPECT_EQ(back->frm.offset_estimate, exec::FrmParams::OffsetEstimate::kWindowMean);
  EXPECT_EQ(back->frm.offset_memory, 25);
  EXPECT_DOUBLE_EQ(back->frm.buffer, 0.08);
  EXPECT_DOUBLE_EQ(back->observation_timeout_s, 5);

  s = ParseExecutionSettings(json::parse(R"({"options": {"frm": false}})"), &errors);
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->frm.enabled);
}

TEST(ExecuteSettingsTest, BadFieldsAreNamed) {
  ValidationErrors errors;
  EXPECT_FALSE(ParseExecutionSettings(
      json::parse(R"({"mode": "dance", "options": {"frm": {"window": 0, "p_f": 2,
          "tolerance": 0.2, "threshold": 0.1, "offset_estimator": "median", "offset_memory": 0},
          "seed": -1, "observation_timeout_s": 7200}})"),
      &errors));
  std::vector<std::string> pointers;
  for (const FieldError& e : errors.errors) pointers.push_back(e.pointer);
  for (const char* p :
       {"/mode", "/options/frm/window", "/options/frm/p_f", "/options/frm/threshold",
        "/options/frm/offset_estimator", "/options/frm/offset_memory", "/options/seed",
        "/options/observation_timeout_s"}) {
    EXPECT_NE(std::find(pointers.begin(), pointers.end(), p), pointers.end()) << p;
  }
  EXPECT_FALSE(ParseExecutionSettings(json::parse(R"({"options": {"frm": 3}})"), &errors));
  EXPECT_EQ(errors.errors.at(0).pointer, "/options/frm");
}

TEST(ExecutePlanTest, ThePlanBufferIsReadWhenTheOrderStatesOne) {
  EXPECT_DOUBLE_EQ(PlanBuffer(json::parse(PalletOrder())), 0);
  EXPECT_DOUBLE_EQ(PlanBuffer(json::parse(PalletOrder(R"({"buffer": 0.1})"))), 0.1);
  EXPECT_DOUBLE_EQ(PlanBuffer(json::parse(PalletOrder(R"({"buffer": "x"})"))), 0);
}

TEST(ExecutePlanTest, RunsEveryPlacementThroughTheCallersPlannerAndObserver) {
  const std::string order = PalletOrder();
  const std::string plan = PlanOf(order);
  ExecutePlanInput input;
  input.order_text = order;
  input.plan_text = plan;
  input.cell = exec::KukaKr120R2500Pro();
  StraightMotion motion;
  PerfectCell cell;
  Recorder sink;
  std::optional<std::string> sku;
  Result<ExecutePlanResult> result =
      ExecutePlan(input, &motion, &cell, sink, nullptr,
                  [&](const Instance& instance) { sku = instance.items()[0].sku; });
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(sku, "CARTON");
  EXPECT_EQ(result->summary.placements, 4);
  EXPECT_EQ(cell.calls, 4);
  EXPECT_EQ(sink.Count("placed"), 4);
  EXPECT_EQ(sink.Count("done"), 1);
  // A plan made without options.buffer: the executor warns.
  EXPECT_EQ(sink.Count("warning"), 1);
  EXPECT_EQ(result->summary_json["placements"], 4);
}

TEST(ExecutePlanTest, BadDocumentsAreInvalidArgumentsWithPointers) {
  ExecutePlanInput input;
  input.cell = exec::KukaKr120R2500Pro();
  StraightMotion motion;
  PerfectCell cell;
  Recorder sink;
  ValidationErrors errors;
  input.order_text = R"({"bin": {"size": [0, 1, 1]}, "items": []})";
  input.plan_text = "{}";
  Result<ExecutePlanResult> r = ExecutePlan(input, &motion, &cell, sink, &errors);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("invalid order"), std::string::npos);
  EXPECT_FALSE(errors.errors.empty());

  const std::string order = PalletOrder();
  input.order_text = order;
  input.plan_text = R"({"bins": "no"})";
  r = ExecutePlan(input, &motion, &cell, sink, &errors);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("invalid plan"), std::string::npos);
  EXPECT_EQ(motion.calls, 0);
}

TEST(ExecutePlanTest, LiveModeNeedsTheCallersObserver) {
  const std::string order = PalletOrder();
  const std::string plan = PlanOf(order);
  ExecutePlanInput input;
  input.order_text = order;
  input.plan_text = plan;
  input.cell = exec::KukaKr120R2500Pro();
  input.settings.mode = exec::ExecutionMode::kLive;
  StraightMotion motion;
  Recorder sink;
  Result<ExecutePlanResult> r = ExecutePlan(input, &motion, nullptr, sink);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
}

TEST(ExecutePlanTest, PlanPlacementsFromStatsOrBins) {
  EXPECT_EQ(PlanPlacements(json::parse(R"({"stats": {"placed": 7}})")), 7);
  EXPECT_EQ(
      PlanPlacements(json::parse(R"({"bins": [{"placements": [1, 2]}, {"placements": [3]}]})")), 3);
  EXPECT_FALSE(PlanPlacements(json::parse("[]")));
}

// The real arm planner and the simulated cell: every box placed, segments timed. The cell's arm
// is exact (no placement error): the plan's cartons touch (no planner reserves options.buffer
// yet), and a retry's regrasp of a box that landed against its neighbour is refused by the
// motion planner as a collision.
TEST(ExecutePlanTest, SimulatesOnAReferenceCell) {
  const std::string order = PalletOrder(R"({"buffer": 0.1})");
  const std::string plan = PlanOf(order);
  ExecutePlanInput input;
  input.order_text = order;
  input.plan_text = plan;
  input.cell = exec::KukaKr120R2500Pro();
  input.cell.error_model = {0, 0, 0, 0, 0, 0, 0};
  Recorder sink;
  Result<ExecutePlanResult> r = ExecutePlan(input, nullptr, nullptr, sink);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->summary.placements, 4);
  EXPECT_GE(sink.Count("segment"), 4 * 7);  // pick .. retreat per box
  EXPECT_EQ(sink.Count("warning"), 0);      // the order reserved a buffer
  EXPECT_GT(r->summary.duration, 0);
}

// What the stream carries: each segment event as its JSON line, read back; the motion tests'
// independent checker then finds the whole run within the joint limits, speeds and
// accelerations, and continuous from segment to segment.
TEST(ExecutePlanTest, StreamedSegmentsPassTheIndependentTrajectoryChecker) {
  struct Lines : exec::ExecutionSink {
    Status Emit(const exec::ExecutionEvent& e) override {
      lines.push_back(ExecutionEventToJson(e, nullptr).dump());
      return Status::Ok();
    }
    std::vector<std::string> lines;
  } sink;
  const std::string order = PalletOrder(R"({"buffer": 0.1})");
  const std::string plan = PlanOf(order);
  ExecutePlanInput input;
  input.order_text = order;
  input.plan_text = plan;
  input.cell = exec::KukaKr150R3100_2();
  input.cell.error_model = {0, 0, 0, 0, 0, 0, 0};  // see SimulatesOnAReferenceCell
  Result<ExecutePlanResult> r = ExecutePlan(input, nullptr, nullptr, sink);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  std::vector<exec::Segment> segments;
  for (const std::string& text : sink.lines) {
    const json line = json::parse(text);
    if (line["type"] != "segment") continue;
    std::optional<exec::Segment> s = ParseSegmentJson(line["segment"]);
    ASSERT_TRUE(s) << text;
    segments.push_back(*s);
  }
  ASSERT_GE(segments.size(), 4u * 7u);
  EXPECT_EQ(exec::testing::CheckContinuity(segments), std::vector<std::string>{});
  const std::vector<exec::JointSample> samples =
      exec::testing::SampleAll(segments, input.cell.rate_hz);
  EXPECT_GT(samples.size(), segments.size());
  EXPECT_EQ(exec::testing::CheckLimits(input.cell.limits, samples), std::vector<std::string>{});
}

}  // namespace
}  // namespace jp::api
