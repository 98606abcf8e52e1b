// An execution's events and summary as JSON (README "Robot executor"): each event is one object,
// a line of the NDJSON trajectory stream (the service's event log adds "seq" in front). Units as
// the cell document: metres, degrees, seconds; box poses are in the bin frame ({"x", "y", "z",
// "yaw_deg"}: the base centre and the yaw about z), joint values in the controller's degrees.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/order_json.h"
#include "core/model/instance.h"
#include "executor/execute.h"

namespace jp::api {

// {"type": "segment", "bin", "step", "attempt", "item", "sku"?, "unit", then by type:
//  segment: "segment": {"stage", "start_time", "duration", "carrying", "format", then by
//           format: 1 (rest to rest) "knots_deg", "durations", "accel_times"; 2 (blended)
//           "points": [{"t", "q_deg", "v_deg_s"}], constant acceleration between points};
//  attempt: "target", "command";  sensed and placed: "sensed";  fault_score: "assessment";
//  retry: "command", "assessment";  offset: "offset", "message";  warning,
//  manual_intervention: "message"}.
// `instance` (may be null) supplies the sku of `item`.
nlohmann::ordered_json ExecutionEventToJson(const exec::ExecutionEvent& event,
                                            const Instance* instance);
// The "done" line's summary (and the execute job's result).
nlohmann::ordered_json ExecutionSummaryToJson(const exec::ExecutionSummary& summary);

nlohmann::ordered_json BoxPoseToJson(const exec::BoxPose& pose);
nlohmann::ordered_json OffsetToJson(const exec::Offset& offset);
// {"x", "y", "z", "yaw_deg"}: each within +-100 m and +-360 degrees, else errors at `at`/key.
std::optional<exec::BoxPose> ParseBoxPose(const nlohmann::json& pose, const std::string& at,
                                          ValidationErrors* errors);

// A segment event's "segment" object read back (for expanding samples); nullopt when it is not
// one ExecutionEventToJson writes.
std::optional<exec::Segment> ParseSegmentJson(const nlohmann::json& segment);

// The segment expanded at the controller rate (exec::Sample): "samples": [{"t", "q_deg"}...]
// replaces knots_deg, durations and accel_times (or points); t in s since the execution began.
nlohmann::ordered_json SegmentWithSamples(const exec::Segment& segment, double rate_hz);

// Samples at most one segment line may expand to (a segment is at most this long at the rate):
// README "Limits".
inline constexpr std::size_t kMaxSamplesPerSegment = 100'000;

}  // namespace jp::api
