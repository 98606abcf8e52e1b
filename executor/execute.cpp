// Execute: the plan's bins, one box at a time, through the FRM loop (fault_recovery.h) with the
// motion planner and the observer behind their interfaces (a fake of either in the tests).
#include "executor/execute.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "executor/simulation/placement_error.h"

namespace jp::exec {
namespace {

// The axis-aligned extent of a box's footprint at its pose (its rotated rectangle's hull).
struct Extent {
  double lo[2], hi[2];
};
Extent FootprintExtent(const std::array<double, 3>& size, const BoxPose& pose) {
  const double c = std::abs(std::cos(pose.yaw)), s = std::abs(std::sin(pose.yaw));
  const double hx = (c * size[0] + s * size[1]) / 2, hy = (s * size[0] + c * size[1]) / 2;
  return {{pose.x - hx, pose.y - hy}, {pose.x + hx, pose.y + hy}};
}

// The fraction of a box's reserved buffer its accepted pose uses: the farthest protrusion of its
// footprint beyond the planned footprint, per side, over the buffer reserved on that side.
double BufferUsed(const std::array<double, 3>& size, const BoxPose& planned, const BoxPose& placed,
                  double buffer) {
  if (buffer <= 0) return 0;
  const Extent e = FootprintExtent(size, placed);
  double used = 0;
  for (int axis = 0; axis < 2; ++axis) {
    const double centre = axis == 0 ? planned.x : planned.y;
    const double half = size[axis] / 2, reserve = buffer * size[axis] / 2;
    used = std::max(used, (e.hi[axis] - (centre + half)) / reserve);
    used = std::max(used, ((centre - half) - e.lo[axis]) / reserve);
  }
  return std::max(0.0, used);
}

struct PendingBox {
  const Placement* placement = nullptr;
  std::array<double, 3> size{};  // metres
  BoxPose planned;               // the plan's base centre, yaw 0
  BoxPose target;                // after the feedback shifts
};

// The feedback to the placement planner (§VI-A): a later target whose footprint now intersects
// a box accepted at its sensed pose moves away from it, along the axis that needs the smaller
// move, by at most its own buffer (buffer x d / 2 from the plan, all shifts together).
bool ShiftAway(PendingBox& box, const SceneBox& placed, double buffer) {
  const double z_lo = std::max(box.target.z, placed.pose.z);
  const double z_hi = std::min(box.target.z + box.size[2], placed.pose.z + placed.size[2]);
  if (z_hi - z_lo <= 1e-9) return false;
  const Extent a = FootprintExtent(placed.size, placed.pose);
  const Extent b = FootprintExtent(box.size, box.target);
  double need[2];
  for (int axis = 0; axis < 2; ++axis) {
    if (a.hi[axis] <= b.lo[axis] || b.hi[axis] <= a.lo[axis]) return false;  // apart
    const double placed_centre = (a.lo[axis] + a.hi[axis]) / 2;
    const double centre = axis == 0 ? box.target.x : box.target.y;
    need[axis] = centre >= placed_centre ? a.hi[axis] - b.lo[axis] : -(b.hi[axis] - a.lo[axis]);
  }
  const int axis = std::abs(need[0]) <= std::abs(need[1]) ? 0 : 1;
  double& coordinate = axis == 0 ? box.target.x : box.target.y;
  const double planned = axis == 0 ? box.planned.x : box.planned.y;
  const double cap = buffer * box.size[axis] / 2;
  const double shifted = std::clamp(coordinate + need[axis], planned - cap, planned + cap);
  if (shifted == coordinate) return false;
  coordinate = shifted;
  return true;
}

class SimulatedObserver : public PlacementObserver {
 public:
  SimulatedObserver(const Cell& cell, const ExecutionOptions& options)
      : error_(cell.error_model, options.seed), camera_(options.camera), seed_(options.seed) {}

  Result<BoxPose> Observe(const AttemptContext& context) override {
    if (context.scene == nullptr) return Status::InvalidArgument("Observe: no scene");
    // Where the arm really puts the box (Eq. 1); the box is set down at the commanded height
    // (the paper ignores z).
    SceneBox placed = context.commanded;
    placed.pose = error_.Place(context.commanded.pose);
    Scene truth = *context.scene;
    truth.placed.push_back(placed);
    // A noise seed per image, from the run's seed (splitmix64 of the image count).
    std::uint64_t z = seed_ + 0x9E3779B97F4A7C15ull * (++images_);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return SenseBox(truth, static_cast<int>(truth.placed.size()) - 1, context.commanded.pose,
                    camera_, z ^ (z >> 31));
  }

 private:
  PlacementErrorSimulator error_;
  TopDownCamera camera_;
  std::uint64_t seed_;
  std::uint64_t images_ = 0;
};

std::string Millimetres(double dx, double dy) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.1f, %.1f) mm", dx * 1000, dy * 1000);
  return text;
}

}  // namespace

const char* ExecutionModeName(ExecutionMode m) {
  switch (m) {
    case ExecutionMode::kSimulate: return "simulate";
    case ExecutionMode::kLive: return "live";
  }
  return "?";
}

const char* EventTypeName(EventType t) {
  switch (t) {
    case EventType::kWarning: return "warning";
    case EventType::kBin: return "bin";
    case EventType::kSegment: return "segment";
    case EventType::kAttempt: return "attempt";
    case EventType::kSensed: return "sensed";
    case EventType::kFaultScore: return "fault_score";
    case EventType::kRetry: return "retry";
    case EventType::kOffset: return "offset";
    case EventType::kManualIntervention: return "manual_intervention";
    case EventType::kPlaced: return "placed";
    case EventType::kDone: return "done";
  }
  return "?";
}

std::unique_ptr<PlacementObserver> MakeSimulatedObserver(const Cell& cell,
                                                         const ExecutionOptions& options) {
  return std::make_unique<SimulatedObserver>(cell, options);
}

Result<ExecutionSummary> Execute(const Instance& instance, const Solution& plan,
                                 double metres_per_tick, const Cell& cell,
                                 const ExecutionOptions& options, MotionPlanner& motion,
                                 PlacementObserver& observer, ExecutionSink& sink) {
  if (!(metres_per_tick > 0) || !std::isfinite(metres_per_tick)) {
    return Status::InvalidArgument("metres_per_tick must be > 0");
  }
  const double buffer = std::max(0.0, options.plan_buffer);
  ExecutionSummary summary;
  FaultRecovery frm(options.frm, options.initial_offset);
  Joints joints = cell.home;
  double clock = 0;
  // Simulate mode leaves the cup on each released box and retreats as the next move's first
  // stage, blended into its way to the next grasp (the simulated sensing does not need the
  // arm out of view). Live mode retreats within each move: the cell measures the placed box
  // with the arm clear of it, at rest above the stack.
  const bool retreat_with_next = options.mode == ExecutionMode::kSimulate;
  bool on_release = false;  // the arm rests on the box it released last
  double buffer_used_total = 0;

  ExecutionEvent event;
  const auto emit = [&](EventType type) {
    event.type = type;
    return sink.Emit(event);
  };
  const auto emit_segments = [&](const MovePlan& move) -> Status {
    for (const Segment& segment : move.segments) {
      event.segment = segment;
      if (Status s = emit(EventType::kSegment); !s.ok()) return s;
      clock = std::max(clock, segment.start_time + segment.Duration());
    }
    event.segment.reset();
    joints = move.end;
    summary.rrt_calls += move.rrt_calls;
    return Status::Ok();
  };
  // The retreat from the last released box of a bin before the bin changes or the run ends;
  // its segments carry that box's bin, step, attempt and item (still in `event`).
  const auto final_retreat = [&](const Scene& scene) -> Status {
    if (!on_release) return Status::Ok();
    on_release = false;
    Result<MovePlan> retreat = motion.PlanRetreat(cell, scene, joints, clock);
    event.message.clear();
    if (!retreat.ok()) {
      if (retreat.status().code() != StatusCode::kFailedPrecondition) return retreat.status();
      event.message = "motion: " + retreat.status().message() + "; the arm is moved clear by hand";
      return emit(EventType::kWarning);
    }
    return emit_segments(*retreat);
  };
  if (options.plan_buffer <= 0) {
    event = {};
    event.message =
        "the plan reserved no buffer (options.buffer 0): every placement error "
        "eats into a neighbour's space";
    if (Status s = emit(EventType::kWarning); !s.ok()) return s;
  }

  const Dims& bin_ticks = instance.bin().size;
  for (int b = 0; b < static_cast<int>(plan.bins.size()); ++b) {
    Scene scene;
    for (int axis = 0; axis < 3; ++axis) scene.bin_size[axis] = bin_ticks[axis] * metres_per_tick;
    std::vector<PendingBox> boxes;
    for (const Placement& p : plan.bins[b].placements) {
      if (p.item < 0 || p.item >= static_cast<int>(instance.items().size())) {
        return Status::InvalidArgument("plan bin " + std::to_string(b) + ": item " +
                                       std::to_string(p.item) + " is not in the instance");
      }
      PendingBox box;
      box.placement = &p;
      for (int axis = 0; axis < 3; ++axis) box.size[axis] = p.size[axis] * metres_per_tick;
      box.planned = {(p.position.x + p.size[0] / 2.0) * metres_per_tick,
                     (p.position.y + p.size[1] / 2.0) * metres_per_tick,
                     p.position.z * metres_per_tick, 0};
      box.target = box.planned;
      boxes.push_back(box);
    }
    std::stable_sort(boxes.begin(), boxes.end(), [](const PendingBox& x, const PendingBox& y) {
      return x.placement->sequence < y.placement->sequence;
    });
    event = {};
    event.bin = b;
    if (Status s = emit(EventType::kBin); !s.ok()) return s;

    for (int step = 0; step < static_cast<int>(boxes.size()); ++step) {
      PendingBox& box = boxes[step];
      const std::array<double, 2> footprint{box.size[0], box.size[1]};
      BoxPose command = frm.Command(box.target);
      std::optional<BoxPose> from;  // the conveyor first, the sensed pose on a retry
      BoxPose accepted = box.target;
      for (int attempt = 0;; ++attempt) {
        event = {};
        event.bin = b;
        event.step = step;
        event.attempt = attempt;
        event.item = box.placement->item;
        event.unit = box.placement->unit;
        event.target = box.target;
        event.command = command;
        if (attempt == 0 && (box.target.x != box.planned.x || box.target.y != box.planned.y)) {
          event.message = "target shifted by the feedback " +
                          Millimetres(box.target.x - box.planned.x, box.target.y - box.planned.y);
        }
        if (Status s = emit(EventType::kAttempt); !s.ok()) return s;
        event.message.clear();
        ++summary.attempts;

        MoveRequest request;
        request.box_size = box.size;
        request.from = from;
        request.to = command;
        request.start = joints;
        request.start_time = clock;
        request.retreat_first = on_release;
        request.end_on_release = retreat_with_next;
        Result<MovePlan> move = motion.PlanMove(cell, scene, request);
        if (!move.ok()) {
          if (move.status().code() != StatusCode::kFailedPrecondition) {
            return Status(move.status().code(), "bin " + std::to_string(b) + " step " +
                                                    std::to_string(step) + ": " +
                                                    move.status().message());
          }
          // The arm cannot make this move (a neighbour placed off target intrudes, the target
          // is out of reach): stopping the cell for the rest of the plan helps nobody, so a
          // person puts the box at its target and the run goes on from where the arm is.
          ++summary.manual_interventions;
          event.message = "motion: " + move.status().message() + "; placed by hand at the target";
          if (Status s = emit(EventType::kManualIntervention); !s.ok()) return s;
          event.message.clear();
          accepted = box.target;
          break;
        }
        if (Status s = emit_segments(*move); !s.ok()) return s;
        on_release = retreat_with_next;

        AttemptContext context;
        context.bin = b;
        context.step = step;
        context.attempt = attempt;
        context.commanded = {box.size, command};
        context.scene = &scene;
        Result<BoxPose> observed = observer.Observe(context);
        if (!observed.ok()) {
          if (observed.status().code() != StatusCode::kNotFound) return observed.status();
          // Not seen (dropped): a person puts the box at its target.
          ++summary.rectifications;
          ++summary.manual_interventions;
          event.message = "box not seen: " + observed.status().message();
          if (Status s = emit(EventType::kManualIntervention); !s.ok()) return s;
          event.message.clear();
          accepted = box.target;
          break;
        }
        event.sensed = *observed;
        if (Status s = emit(EventType::kSensed); !s.ok()) return s;

        const FrmDecision decision =
            frm.Observe(footprint, box.target, command, *observed, attempt);
        event.assessment = decision.assessment;
        if (Status s = emit(EventType::kFaultScore); !s.ok()) return s;
        if (decision.assessment.state != PlacementState::kFaultFree) ++summary.rectifications;
        if (decision.offset_updated) {
          event.offset = frm.offset();
          event.message = decision.trigger;
          if (Status s = emit(EventType::kOffset); !s.ok()) return s;
          event.message.clear();
        }
        if (decision.action == FrmAction::kRetry) {
          event.command = decision.command;
          if (Status s = emit(EventType::kRetry); !s.ok()) return s;
          command = decision.command;
          from = *observed;
          continue;
        }
        if (decision.action == FrmAction::kManualIntervention) {
          ++summary.manual_interventions;
          event.message = "faulty after " + std::to_string(attempt) + " retries";
          if (Status s = emit(EventType::kManualIntervention); !s.ok()) return s;
          event.message.clear();
          accepted = box.target;  // set right by hand
        } else {
          accepted = *observed;
        }
        break;
      }

      event.sensed = accepted;
      if (Status s = emit(EventType::kPlaced); !s.ok()) return s;
      ++summary.placements;
      buffer_used_total += BufferUsed(box.size, box.planned, accepted, buffer);
      const SceneBox placed{box.size, accepted};
      scene.placed.push_back(placed);
      for (int later = step + 1; later < static_cast<int>(boxes.size()); ++later) {
        ShiftAway(boxes[later], placed, buffer);
      }
    }
    if (Status s = final_retreat(scene); !s.ok()) return s;
  }

  summary.duration = clock;
  summary.picks_per_hour = clock > 0 ? summary.placements * 3600.0 / clock : 0;
  summary.buffer_consumed = summary.placements > 0 ? buffer_used_total / summary.placements : 0;
  summary.final_offset = frm.offset();
  event = {};
  event.offset = summary.final_offset;
  if (Status s = emit(EventType::kDone); !s.ok()) return s;
  return summary;
}

}  // namespace jp::exec
