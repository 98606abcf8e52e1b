// The one "execute a plan" use case, shared by `jampacker execute` and the service's workers
// (like api/pack_order.h): the plan job's order and plan documents, a cell and the execution
// settings -> validated model -> exec::Execute, with the sink and observer the caller supplies
// (a simulated observer by default in simulate mode) -> the summary.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/order_json.h"
#include "core/model/status.h"
#include "executor/execute.h"
#include "executor/motion/motion_planner.h"

namespace jp::api {

// Documented bounds of an execution (README "Limits").
inline constexpr std::int64_t kMaxExecutionPlacements = 2000;  // the plan's placed units
inline constexpr double kDefaultObservationTimeoutS = 60;
inline constexpr double kMaxObservationTimeoutS = 3600;
inline constexpr double kMaxPlanBuffer = 0.5;  // order options.buffer, frm.buffer

// What POST /v1/jobs/{id}/executions (and the CLI's flags) ask for.
struct ExecutionSettings {
  exec::ExecutionMode mode = exec::ExecutionMode::kSimulate;
  exec::FrmParams frm;
  bool frm_buffer_given = false;  // frm.buffer was given; else it follows the plan's buffer
  std::uint64_t seed = 1;
  double observation_timeout_s = kDefaultObservationTimeoutS;  // live mode, per observation
};

// {"mode": "simulate"|"live", "options": {"frm": true|false|{...}, "seed": N,
//  "observation_timeout_s": S}} at `at` (the body's own pointer, "" for a body). Every member
// is optional; errors name their field. frm object members: enabled, buffer, tolerance,
// threshold, p_ff, p_fs, p_f, alpha, score_threshold, window, max_retries, learn_yaw,
// retry_negated_error, offset_estimator ("filtered" | "window_mean"), offset_memory.
std::optional<ExecutionSettings> ParseExecutionSettings(const nlohmann::json& body,
                                                        ValidationErrors* errors);
// The settings as stored with an execute job (ParseExecutionSettings reads it back).
nlohmann::ordered_json ExecutionSettingsToJson(const ExecutionSettings& settings);

// What an execute job stores (its order_json): the request as accepted, the cell resolved to its
// full document, so a later change of the stored cell or of a reference cell does not change a
// queued execution.
struct ExecutionRequest {
  std::string plan_job;        // the pack job whose plan runs
  std::string cell_id;         // a stored cell ("" for a reference cell)
  std::string cell_reference;  // a reference cell's name ("" for a stored cell)
  nlohmann::json cell;         // the cell document (api::CellToJson)
  ExecutionSettings settings;
};
std::string ExecutionRequestToJson(const ExecutionRequest& request);
// nullopt (errors set) when `text` is not what ExecutionRequestToJson writes.
std::optional<ExecutionRequest> ParseExecutionRequest(std::string_view text,
                                                      ValidationErrors* errors);

// The order's options.buffer when it states one (0 otherwise: every plan today).
double PlanBuffer(const nlohmann::json& order_document);

struct ExecutePlanInput {
  std::string_view order_text;  // the plan job's order document
  std::string_view plan_text;   // its plan (a job's result)
  exec::Cell cell;
  ExecutionSettings settings;
  exec::Offset initial_offset;  // the cell's learned offset
};

struct ExecutePlanResult {
  exec::ExecutionSummary summary;
  nlohmann::ordered_json summary_json;
  Instance instance;  // the order's, for the events' skus
};

// Placements of a plan document (stats.placed, else the bins' placements counted); nullopt when
// the document has neither.
std::optional<std::int64_t> PlanPlacements(const nlohmann::json& plan);

// kInvalidArgument "invalid order: ..." / "invalid plan: ..." (field errors in *errors when
// given) or "the plan places N units; an execution takes at most 2000"; then Execute's own
// statuses. `motion` null: the real arm planner (exec::MakeArmMotionPlanner, seeded); `observer`
// null: the simulated cell in simulate mode, kInvalidArgument in live mode. `on_parsed` (may be
// null) sees the order's instance before the first event.
Result<ExecutePlanResult> ExecutePlan(const ExecutePlanInput& input, exec::MotionPlanner* motion,
                                      exec::PlacementObserver* observer, exec::ExecutionSink& sink,
                                      ValidationErrors* errors = nullptr,
                                      const std::function<void(const Instance&)>& on_parsed = {});

}  // namespace jp::api
