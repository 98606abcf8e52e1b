#include "api/execution_json.h"

#include <cmath>
#include <numbers>

#include "api/json_fields.h"

namespace jp::api {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Poses to the micrometre and microdegree; samples to 1e-9 (s, degrees). Segments are written
// exactly (shortest round-trip doubles): read back from the stream, they are the executor's own,
// so an independent check of the stream finds what the planner produced (times continuous to
// the last bit, speeds and accelerations within the limits without rounding slack).
ordered_json Round(double v, double step) {
  return ordered_json(JsonNumber(std::round(v * (1 / step)) / (1 / step)));
}
ordered_json Micro(double v) { return Round(v, 1e-6); }
ordered_json Nano(double v) { return Round(v, 1e-9); }

ordered_json Exact(double v) { return ordered_json(JsonNumber(v)); }

ordered_json JointsDeg(const exec::Joints& q, bool exact) {
  ordered_json out = ordered_json::array();
  for (double v : q) out.push_back(exact ? Exact(v / kDeg) : Nano(v / kDeg));
  return out;
}

ordered_json AssessmentToJson(const exec::FaultAssessment& a) {
  return {
      {"state", exec::PlacementStateName(a.state)},
      {"score", Micro(a.score)},
      {"error",
       {{"x", Micro(a.error.x)}, {"y", Micro(a.error.y)}, {"yaw_deg", Micro(a.error.yaw / kDeg)}}}};
}

// Format 2 (blended): "points" [{"t" (s since the segment's start), "q_deg", "v_deg_s"}], the
// acceleration constant between consecutive points.
ordered_json BlendedSegmentToJson(const exec::Segment& s) {
  ordered_json points = ordered_json::array();
  for (const exec::MotionPoint& p : s.points) {
    ordered_json v = ordered_json::array();
    for (double x : p.velocity) v.push_back(Exact(x / kDeg));
    points.push_back({{"t", Exact(p.time)}, {"q_deg", JointsDeg(p.q, true)}, {"v_deg_s", v}});
  }
  return {{"stage", exec::StageName(s.stage)},
          {"start_time", Exact(s.start_time)},
          {"duration", Exact(s.Duration())},
          {"carrying", s.carrying},
          {"format", 2},
          {"points", std::move(points)}};
}

ordered_json SegmentToJson(const exec::Segment& s) {
  if (s.Blended()) return BlendedSegmentToJson(s);
  ordered_json knots = ordered_json::array();
  for (const exec::Joints& q : s.knots) knots.push_back(JointsDeg(q, true));
  ordered_json durations = ordered_json::array(), accel = ordered_json::array();
  for (double d : s.durations) durations.push_back(Exact(d));
  for (double a : s.accel_times) accel.push_back(Exact(a));
  return {{"stage", exec::StageName(s.stage)},
          {"start_time", Exact(s.start_time)},
          {"duration", Exact(s.Duration())},
          {"carrying", s.carrying},
          {"format", 1},
          {"knots_deg", std::move(knots)},
          {"durations", std::move(durations)},
          {"accel_times", std::move(accel)}};
}

std::optional<double> FiniteNumber(const json& v) {
  if (!v.is_number()) return std::nullopt;
  const double d = v.get<double>();
  if (!std::isfinite(d)) return std::nullopt;
  return d;
}

}  // namespace

ordered_json BoxPoseToJson(const exec::BoxPose& p) {
  return {
      {"x", Micro(p.x)}, {"y", Micro(p.y)}, {"z", Micro(p.z)}, {"yaw_deg", Micro(p.yaw / kDeg)}};
}

ordered_json OffsetToJson(const exec::Offset& o) {
  return {
      {"x", Micro(o.x)}, {"y", Micro(o.y)}, {"z", Micro(o.z)}, {"yaw_deg", Micro(o.yaw / kDeg)}};
}

ordered_json ExecutionEventToJson(const exec::ExecutionEvent& e, const Instance* instance) {
  using exec::EventType;
  ordered_json o = {{"type", exec::EventTypeName(e.type)}};
  if (e.type != EventType::kWarning && e.type != EventType::kDone) {
    o["bin"] = e.bin;
    if (e.type != EventType::kBin) {
      o["step"] = e.step;
      o["attempt"] = e.attempt;
      o["item"] = e.item;
      if (instance && e.item >= 0 && e.item < static_cast<int>(instance->items().size())) {
        o["sku"] = instance->items()[e.item].sku;
      }
      o["unit"] = e.unit;
    }
  }
  switch (e.type) {
    case EventType::kSegment:
      if (e.segment) o["segment"] = SegmentToJson(*e.segment);
      break;
    case EventType::kAttempt:
      o["target"] = BoxPoseToJson(e.target);
      o["command"] = BoxPoseToJson(e.command);
      break;
    case EventType::kSensed:
    case EventType::kPlaced: o["sensed"] = BoxPoseToJson(e.sensed); break;
    case EventType::kFaultScore: o["assessment"] = AssessmentToJson(e.assessment); break;
    case EventType::kRetry:
      o["command"] = BoxPoseToJson(e.command);
      o["assessment"] = AssessmentToJson(e.assessment);
      break;
    case EventType::kOffset: o["offset"] = OffsetToJson(e.offset); break;
    default: break;
  }
  if (!e.message.empty()) o["message"] = e.message;
  return o;
}

ordered_json ExecutionSummaryToJson(const exec::ExecutionSummary& s) {
  return {{"placements", s.placements},
          {"attempts", s.attempts},
          {"rectifications", s.rectifications},
          {"manual_interventions", s.manual_interventions},
          {"duration", Round(s.duration, 1e-3)},
          {"picks_per_hour", Round(s.picks_per_hour, 0.1)},
          {"rrt_calls", s.rrt_calls},
          {"buffer_consumed", Micro(s.buffer_consumed)},
          {"final_offset", OffsetToJson(s.final_offset)}};
}

std::optional<exec::BoxPose> ParseBoxPose(const json& pose, const std::string& at,
                                          ValidationErrors* errors) {
  FieldReader r(errors, 10);
  if (!r.Object(pose, at)) return std::nullopt;
  exec::BoxPose out;
  struct Field {
    const char* key;
    double limit, scale;
    double* into;
  };
  const Field fields[] = {{"x", 100, 1, &out.x},
                          {"y", 100, 1, &out.y},
                          {"z", 100, 1, &out.z},
                          {"yaw_deg", 360, kDeg, &out.yaw}};
  for (const Field& f : fields) {
    const std::string p = at + "/" + f.key;
    const json* v = r.Member(pose, f.key, p, true);
    if (!v) continue;
    const std::string unit = f.scale == 1 ? " m" : " degrees";
    std::optional<double> n = r.NumberIn(*v, p, -f.limit, f.limit,
                                         "must be a number in [-" + FormatNumber(f.limit) + ", " +
                                             FormatNumber(f.limit) + "]" + unit);
    if (n) *f.into = *n * f.scale;
  }
  if (r.failed()) return std::nullopt;
  return out;
}

std::optional<exec::Segment> ParseSegmentJson(const json& j) {
  if (!j.is_object()) return std::nullopt;
  exec::Segment s;
  const auto stage = j.find("stage");
  if (stage == j.end() || !stage->is_string()) return std::nullopt;
  bool known = false;
  for (exec::Stage st : {exec::Stage::kPick, exec::Stage::kLift, exec::Stage::kTransfer,
                         exec::Stage::kApproach, exec::Stage::kPlace, exec::Stage::kRelease,
                         exec::Stage::kRetreat, exec::Stage::kRegrasp, exec::Stage::kHome}) {
    if (*stage == exec::StageName(st)) {
      s.stage = st;
      known = true;
    }
  }
  if (!known) return std::nullopt;
  std::optional<double> start =
      j.contains("start_time") ? FiniteNumber(j["start_time"]) : std::nullopt;
  if (!start) return std::nullopt;
  s.start_time = *start;
  s.carrying = j.value("carrying", false);
  auto joints = [](const json& v, double scale) -> std::optional<exec::Joints> {
    if (!v.is_array() || v.size() != 6) return std::nullopt;
    exec::Joints q{};
    for (int i = 0; i < 6; ++i) {
      std::optional<double> d = FiniteNumber(v[i]);
      if (!d) return std::nullopt;
      q[i] = *d * scale;
    }
    return q;
  };
  const auto format = j.find("format");
  if (format != j.end() && *format == 2) {
    const auto points = j.find("points");
    if (points == j.end() || !points->is_array() || points->size() < 2) return std::nullopt;
    for (const json& p : *points) {
      if (!p.is_object() || !p.contains("t") || !p.contains("q_deg") || !p.contains("v_deg_s")) {
        return std::nullopt;
      }
      std::optional<double> t = FiniteNumber(p["t"]);
      std::optional<exec::Joints> q = joints(p["q_deg"], kDeg), v = joints(p["v_deg_s"], kDeg);
      if (!t || !q || !v) return std::nullopt;
      if (s.points.empty() ? *t != 0 : !(*t > s.points.back().time)) return std::nullopt;
      s.points.push_back({*t, *q, *v});
    }
    return s;
  }
  if (format != j.end() && *format != 1) return std::nullopt;
  auto numbers = [&](const char* key, std::vector<double>* out) {
    auto it = j.find(key);
    if (it == j.end() || !it->is_array()) return false;
    for (const json& v : *it) {
      std::optional<double> d = FiniteNumber(v);
      if (!d) return false;
      out->push_back(*d);
    }
    return true;
  };
  if (!numbers("durations", &s.durations) || !numbers("accel_times", &s.accel_times)) {
    return std::nullopt;
  }
  auto knots = j.find("knots_deg");
  if (knots == j.end() || !knots->is_array() || knots->empty()) return std::nullopt;
  for (const json& k : *knots) {
    std::optional<exec::Joints> q = joints(k, kDeg);
    if (!q) return std::nullopt;
    s.knots.push_back(*q);
  }
  const std::size_t edges = s.knots.size() == 1 ? 1 : s.knots.size() - 1;
  if (s.durations.size() != edges || s.accel_times.size() != edges) return std::nullopt;
  return s;
}

ordered_json SegmentWithSamples(const exec::Segment& segment, double rate_hz) {
  ordered_json out = SegmentToJson(segment);
  out.erase("knots_deg");
  out.erase("durations");
  out.erase("accel_times");
  out.erase("points");
  out["rate_hz"] = ordered_json(JsonNumber(rate_hz));
  // A segment too long to expand keeps its knots (a bound on one line, not expected in practice).
  if (!(segment.Duration() * rate_hz < static_cast<double>(kMaxSamplesPerSegment))) {
    return SegmentToJson(segment);
  }
  ordered_json samples = ordered_json::array();
  for (const exec::JointSample& s : exec::Sample(segment, rate_hz)) {
    samples.push_back({{"t", Nano(s.time)}, {"q_deg", JointsDeg(s.q, false)}});
  }
  out["samples"] = std::move(samples);
  return out;
}

}  // namespace jp::api
