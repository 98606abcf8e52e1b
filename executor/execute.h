// The executor's one entry point: a plan in, the robot's run out as events. For every bin, in
// each bin's placement sequence (top-down buildable), one box at a time: the FRM's corrected
// command, the motion planner's segments, the observation of where the box landed (simulated or
// sent by a live cell: one code path), the fault score, retries, learned offsets, manual
// interventions; feedback to the placement planner (later targets shifted away from boxes that
// consumed their buffer), and the buffer consumed reported at the end.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/model/instance.h"
#include "core/model/solution.h"
#include "core/model/status.h"
#include "executor/cell/cell.h"
#include "executor/frm/fault_recovery.h"
#include "executor/motion/motion_planner.h"
#include "executor/perception/top_down_sensing.h"

namespace jp::exec {

enum class ExecutionMode { kSimulate, kLive };
const char* ExecutionModeName(ExecutionMode m);  // "simulate", "live"

struct ExecutionOptions {
  ExecutionMode mode = ExecutionMode::kSimulate;
  FrmParams frm;           // frm.enabled false: the run without FRM (the paper's comparison)
  Offset initial_offset;   // the cell's learned offset from earlier runs (persisted per cell)
  double plan_buffer = 0;  // the order's options.buffer; 0 -> a warning event
  std::uint64_t seed = 1;  // the simulated cell's error model and sensor noise
  TopDownCamera camera;
};

// What the cell is asked to report after each attempt.
struct AttemptContext {
  int bin = 0;
  int step = 0;     // the placement's sequence within its bin
  int attempt = 0;  // 0 for the first placement of the box
  SceneBox commanded;
  const Scene* scene = nullptr;  // the boxes already in the bin, as sensed
};

// Where the placed box is, in the bin frame: simulated (MakeSimulatedObserver) or measured by a
// live cell. kNotFound: the box is not seen (dropped): a manual intervention; kDeadlineExceeded
// or kCancelled stop the run.
class PlacementObserver {
 public:
  virtual ~PlacementObserver() = default;
  virtual Result<BoxPose> Observe(const AttemptContext& context) = 0;
};

// Simulate mode: the cell's error model (simulation/placement_error.h) and a top-down depth
// image of the bin (perception/top_down_sensing.h).
std::unique_ptr<PlacementObserver> MakeSimulatedObserver(const Cell& cell,
                                                         const ExecutionOptions& options);

enum class EventType {
  kWarning,             // message (e.g. the plan reserved no buffer)
  kBin,                 // a bin starts (bin)
  kSegment,             // segment
  kAttempt,             // a placement attempt: target, command
  kSensed,              // the observed pose
  kFaultScore,          // assessment
  kRetry,               // the next command after a faulty or fault-safe attempt
  kOffset,              // the learned offset changed (offset, message = trigger)
  kManualIntervention,  // after k retries, or the box not seen
  kPlaced,              // the box is accepted where it was sensed
  kDone,                // the summary follows in ExecutionSummary
};
const char* EventTypeName(EventType t);  // "warning", "bin", "segment", "attempt", ...

struct ExecutionEvent {
  EventType type = EventType::kWarning;
  int bin = 0, step = 0, attempt = 0;
  int item = 0;  // index into Instance::items()
  std::int64_t unit = 0;
  std::optional<Segment> segment;
  BoxPose target, command, sensed;
  FaultAssessment assessment;
  Offset offset;
  std::string message;
};

// Receives events in order; a non-OK status stops the run with that status (cancelled, the
// event log is full).
class ExecutionSink {
 public:
  virtual ~ExecutionSink() = default;
  virtual Status Emit(const ExecutionEvent& event) = 0;
};

struct ExecutionSummary {
  int placements = 0;      // boxes accepted
  int attempts = 0;        // placements tried, retries included
  int rectifications = 0;  // faulty or fault-safe attempts (the paper's Fig. 6 count)
  int manual_interventions = 0;
  double duration = 0;        // s of planned robot motion (segments and dwells)
  double picks_per_hour = 0;  // placements / duration
  int rrt_calls = 0;
  double buffer_consumed = 0;  // mean fraction of each box's reserved buffer used
  Offset final_offset;         // to persist for the cell
};

Result<ExecutionSummary> Execute(const Instance& instance, const Solution& plan,
                                 double metres_per_tick, const Cell& cell,
                                 const ExecutionOptions& options, MotionPlanner& motion,
                                 PlacementObserver& observer, ExecutionSink& sink);

}  // namespace jp::exec
