#include "api/execute_plan.h"

#include <cmath>
#include <functional>
#include <memory>

#include "api/execution_json.h"
#include "api/json_fields.h"
#include "api/json_text.h"
#include "executor/motion/arm_motion_planner.h"

namespace jp::api {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

void ReadFrm(FieldReader& r, const json& frm, const std::string& at, ExecutionSettings* s) {
  if (frm.is_boolean()) {
    s->frm.enabled = frm.get<bool>();
    return;
  }
  if (!frm.is_object()) {
    r.Fail(at, "must be true, false or an object of FRM parameters");
    return;
  }
  exec::FrmParams& p = s->frm;
  auto number = [&](const char* key, double lo, double hi, double* out) {
    const json* v = r.Member(frm, key, at + "/" + key, false);
    if (!v) return false;
    std::optional<double> n =
        r.NumberIn(*v, at + "/" + key, lo, hi,
                   "must be a number in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
    if (n) *out = *n;
    return n.has_value();
  };
  auto integer = [&](const char* key, std::int64_t lo, std::int64_t hi, int* out) {
    const json* v = r.Member(frm, key, at + "/" + key, false);
    if (!v) return;
    std::optional<std::int64_t> n =
        r.Integer(*v, at + "/" + key, lo, hi,
                  "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    if (n) *out = static_cast<int>(*n);
  };
  auto boolean = [&](const char* key, bool* out) {
    const json* v = r.Member(frm, key, at + "/" + key, false);
    if (!v) return;
    if (std::optional<bool> b = r.Bool(*v, at + "/" + key)) *out = *b;
  };
  boolean("enabled", &p.enabled);
  s->frm_buffer_given = number("buffer", 0, kMaxPlanBuffer, &p.buffer);
  number("tolerance", 0, 1, &p.tolerance);
  number("threshold", 0, 2, &p.threshold);
  number("p_ff", 0, 1, &p.p_ff);
  number("p_fs", 0, 1, &p.p_fs);
  number("p_f", 0, 1, &p.p_f);
  number("alpha", 0, 10, &p.alpha);
  number("score_threshold", 0, 1, &p.score_threshold);
  integer("window", 1, 100, &p.window);
  integer("max_retries", 0, 10, &p.max_retries);
  boolean("learn_yaw", &p.learn_yaw);
  boolean("retry_negated_error", &p.retry_negated_error);
  using Estimate = exec::FrmParams::OffsetEstimate;
  const std::string estimator_at = at + "/offset_estimator";
  if (const json* v = r.Member(frm, "offset_estimator", estimator_at, false)) {
    if (std::optional<std::string> e = r.OneOf(*v, estimator_at, {"filtered", "window_mean"})) {
      p.offset_estimate = *e == "window_mean" ? Estimate::kWindowMean : Estimate::kFiltered;
    }
  }
  integer("offset_memory", 1, 1000, &p.offset_memory);
  if (frm.contains("tolerance") && frm.contains("threshold") && p.tolerance >= 0 &&
      p.threshold >= 0 && p.threshold < p.tolerance) {
    r.Fail(at + "/threshold", "must be >= tolerance");
  }
}

ordered_json FrmToJson(const ExecutionSettings& s) {
  const exec::FrmParams& p = s.frm;
  ordered_json o = {{"enabled", p.enabled}};
  if (s.frm_buffer_given) o["buffer"] = ordered_json(JsonNumber(p.buffer));
  if (p.tolerance >= 0) o["tolerance"] = ordered_json(JsonNumber(p.tolerance));
  if (p.threshold >= 0) o["threshold"] = ordered_json(JsonNumber(p.threshold));
  o["p_ff"] = ordered_json(JsonNumber(p.p_ff));
  o["p_fs"] = ordered_json(JsonNumber(p.p_fs));
  o["p_f"] = ordered_json(JsonNumber(p.p_f));
  o["alpha"] = ordered_json(JsonNumber(p.alpha));
  o["score_threshold"] = ordered_json(JsonNumber(p.score_threshold));
  o["window"] = p.window;
  o["max_retries"] = p.max_retries;
  o["learn_yaw"] = p.learn_yaw;
  o["retry_negated_error"] = p.retry_negated_error;
  o["offset_estimator"] = p.offset_estimate == exec::FrmParams::OffsetEstimate::kWindowMean
                              ? "window_mean"
                              : "filtered";
  o["offset_memory"] = p.offset_memory;
  return o;
}

}  // namespace

std::optional<ExecutionSettings> ParseExecutionSettings(const json& body,
                                                        ValidationErrors* errors) {
  *errors = {};
  FieldReader r(errors, 100);
  if (!r.Object(body, "")) return std::nullopt;
  ExecutionSettings s;
  if (const json* v = r.Member(body, "mode", "/mode", false)) {
    if (std::optional<std::string> m = r.OneOf(*v, "/mode", {"simulate", "live"})) {
      s.mode = *m == "live" ? exec::ExecutionMode::kLive : exec::ExecutionMode::kSimulate;
    }
  }
  if (const json* o = r.Member(body, "options", "/options", false); o && r.Object(*o, "/options")) {
    if (const json* v = r.Member(*o, "frm", "/options/frm", false)) {
      ReadFrm(r, *v, "/options/frm", &s);
    }
    if (const json* v = r.Member(*o, "seed", "/options/seed", false)) {
      std::optional<std::int64_t> seed = r.Integer(*v, "/options/seed", 0, std::int64_t{1} << 53,
                                                   "must be an integer in [0, 9007199254740992]");
      if (seed) s.seed = static_cast<std::uint64_t>(*seed);
    }
    if (const json* v =
            r.Member(*o, "observation_timeout_s", "/options/observation_timeout_s", false)) {
      std::optional<double> t =
          r.NumberIn(*v, "/options/observation_timeout_s", 0.001, kMaxObservationTimeoutS,
                     "must be a number in [0.001, 3600] (seconds)");
      if (t) s.observation_timeout_s = *t;
    }
  }
  r.Finish();
  if (r.failed()) return std::nullopt;
  return s;
}

ordered_json ExecutionSettingsToJson(const ExecutionSettings& s) {
  return {{"mode", exec::ExecutionModeName(s.mode)},
          {"options",
           {{"frm", FrmToJson(s)},
            {"seed", s.seed},
            {"observation_timeout_s", ordered_json(JsonNumber(s.observation_timeout_s))}}}};
}

std::string ExecutionRequestToJson(const ExecutionRequest& r) {
  ordered_json o = {
      {"plan_job", r.plan_job},
      {"cell_id", r.cell_id.empty() ? ordered_json(nullptr) : ordered_json(r.cell_id)},
      {"cell_reference",
       r.cell_reference.empty() ? ordered_json(nullptr) : ordered_json(r.cell_reference)}};
  const ordered_json settings = ExecutionSettingsToJson(r.settings);
  o["mode"] = settings["mode"];
  o["options"] = settings["options"];
  o["cell"] = ordered_json::parse(r.cell.dump());
  return o.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::optional<ExecutionRequest> ParseExecutionRequest(std::string_view text,
                                                      ValidationErrors* errors) {
  std::optional<json> doc = ParseJsonText(text, 16, errors);
  if (!doc) return std::nullopt;
  std::optional<ExecutionSettings> settings = ParseExecutionSettings(*doc, errors);
  if (!settings) return std::nullopt;
  ExecutionRequest r;
  r.settings = *settings;
  auto text_of = [&](const char* key) {
    auto it = doc->find(key);
    return it != doc->end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  r.plan_job = text_of("plan_job");
  r.cell_id = text_of("cell_id");
  r.cell_reference = text_of("cell_reference");
  if (auto it = doc->find("cell"); it != doc->end()) r.cell = *it;
  if (r.plan_job.empty() || !r.cell.is_object()) {
    errors->errors.push_back({"", "an execution names its plan job and carries its cell"});
    return std::nullopt;
  }
  return r;
}

double PlanBuffer(const json& order) {
  if (!order.is_object()) return 0;
  auto options = order.find("options");
  if (options == order.end() || !options->is_object()) return 0;
  auto buffer = options->find("buffer");
  if (buffer == options->end() || !buffer->is_number()) return 0;
  const double b = buffer->get<double>();
  return std::isfinite(b) && b > 0 && b <= kMaxPlanBuffer ? b : 0;
}

std::optional<std::int64_t> PlanPlacements(const json& plan) {
  if (!plan.is_object()) return std::nullopt;
  if (auto stats = plan.find("stats"); stats != plan.end() && stats->is_object()) {
    if (auto placed = stats->find("placed");
        placed != stats->end() && placed->is_number_integer()) {
      return placed->get<std::int64_t>();
    }
  }
  auto bins = plan.find("bins");
  if (bins == plan.end() || !bins->is_array()) return std::nullopt;
  std::int64_t n = 0;
  for (const json& bin : *bins) {
    if (bin.is_object() && bin.contains("placements") && bin["placements"].is_array()) {
      n += static_cast<std::int64_t>(bin["placements"].size());
    }
  }
  return n;
}

Result<ExecutePlanResult> ExecutePlan(const ExecutePlanInput& input, exec::MotionPlanner* motion,
                                      exec::PlacementObserver* observer, exec::ExecutionSink& sink,
                                      ValidationErrors* errors,
                                      const std::function<void(const Instance&)>& on_parsed) {
  ValidationErrors local;
  ValidationErrors& errs = errors ? *errors : local;
  // The order was accepted by this service (or is the CLI's file): read it under the widest
  // limits, as the pack list does.
  OrderLimits limits;
  std::optional<json> order_doc = ParseJsonText(input.order_text, limits.max_depth, &errs);
  if (!order_doc) return Status::InvalidArgument("invalid order: " + errs.Summary());
  std::optional<Order> order = ParseOrder(*order_doc, &errs, limits);
  if (!order) return Status::InvalidArgument("invalid order: " + errs.Summary());
  std::optional<json> plan_doc = ParseJsonText(input.plan_text, limits.max_depth, &errs);
  if (!plan_doc) return Status::InvalidArgument("invalid plan: " + errs.Summary());
  std::optional<Solution> plan = ParsePlan(*order, *plan_doc, &errs);
  if (!plan) return Status::InvalidArgument("invalid plan: " + errs.Summary());
  std::int64_t placements = 0;
  for (const PackedBin& bin : plan->bins)
    placements += static_cast<std::int64_t>(bin.placements.size());
  if (placements > kMaxExecutionPlacements) {
    errs = {};
    errs.errors.push_back(
        {"/stats/placed",
         "an execution takes at most " + std::to_string(kMaxExecutionPlacements) + " placements"});
    return Status::InvalidArgument("the plan places " + std::to_string(placements) +
                                   " units; an execution takes at most " +
                                   std::to_string(kMaxExecutionPlacements));
  }

  exec::ExecutionOptions options;
  options.mode = input.settings.mode;
  options.frm = input.settings.frm;
  options.plan_buffer = PlanBuffer(*order_doc);
  // The FRM's regions follow the buffer the plan reserved, unless the execution names one; a
  // plan without a buffer keeps FrmParams' default (and Execute warns).
  if (!input.settings.frm_buffer_given && options.plan_buffer > 0) {
    options.frm.buffer = options.plan_buffer;
  }
  options.initial_offset = input.initial_offset;
  options.seed = input.settings.seed;

  std::unique_ptr<exec::MotionPlanner> own_motion;
  if (!motion) {
    exec::ArmMotionParams params;
    params.seed = input.settings.seed;
    own_motion = exec::MakeArmMotionPlanner(params);
    motion = own_motion.get();
  }
  std::unique_ptr<exec::PlacementObserver> own_observer;
  if (!observer) {
    if (options.mode == exec::ExecutionMode::kLive) {
      return Status::InvalidArgument("a live execution needs the cell's observations");
    }
    own_observer = exec::MakeSimulatedObserver(input.cell, options);
    observer = own_observer.get();
  }
  if (!motion || !observer) return Status::Internal("the executor built no planner or observer");
  if (on_parsed) on_parsed(order->instance);

  const double metres_per_tick = 0.001 / TicksPerMm(*order);
  Result<exec::ExecutionSummary> summary = exec::Execute(
      order->instance, *plan, metres_per_tick, input.cell, options, *motion, *observer, sink);
  if (!summary.ok()) return summary.status();
  ExecutePlanResult out;
  out.summary = *summary;
  out.summary_json = ExecutionSummaryToJson(*summary);
  out.instance = order->instance;
  return out;
}

}  // namespace jp::api
