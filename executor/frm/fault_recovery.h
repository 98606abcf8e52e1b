// The fault recovery module (Jampacker paper §V, Algorithm 3, Fig. 2-3) for placement errors:
// each attempt's sensed pose is scored against the target's tolerance and threshold regions, a
// faulty or fault-safe placement is retried with the negated (estimated systematic) error
// (fault-safe means "rectify", §VI-B), up to k retries and then a manual intervention; the
// arm's offset (dx, dy, dz as the paper, plus dyaw) is learned from every attempt's error
// (BiasEstimator) or, as the paper, from a monitoring window of the last n.
//
// Regions: the planner reserved `buffer` x the box's dimension along x and along y (split over
// both sides), so the tolerance region is the target footprint grown by tolerance * d / 2 on each
// side of that axis, and the threshold region by threshold * d / 2. A placement is fault-free
// when its sensed footprint (the rotated rectangle) lies inside the tolerance region, fault-safe
// inside the threshold region, faulty otherwise. Score C = 1 - alpha * P with
// P = p_ff * s_ff + p_fs * s_fs + p_f * s_f.
#pragma once

#include <array>
#include <deque>
#include <string>

#include "executor/frm/offset_estimator.h"
#include "executor/motion/motion_planner.h"

namespace jp::exec {

struct FrmParams {
  bool enabled = true;    // false: retries aim at the plan's target again, nothing is learned
  double buffer = 0.1;    // fraction of each dimension the plan reserved (order options.buffer)
  double tolerance = -1;  // Delta as a fraction of the dimension; < 0: the buffer
  double threshold = -1;  // Delta_TH; < 0: 2 x tolerance
  double p_ff = 0, p_fs = 0.5, p_f = 1, alpha = 1;
  double score_threshold = 0.75;  // C_th
  int window = 4;                 // n
  int max_retries = 3;            // k
  bool learn_yaw = true;          // our extension: dyaw as well
  // true: a retry's command is the last command minus the error (Algorithm 3, step 10); false
  // (default): the target plus the re-learned offset, the negated error of the estimated
  // systematic part (docs/executor.md "FRM").
  bool retry_negated_error = false;
  // How the offset is learned: kWindowMean (the paper: the negated mean of the window's errors
  // on a trigger) or kFiltered (default: BiasEstimator, every attempt's error kept over
  // `offset_memory` attempts, shrunk toward zero; docs/executor.md "FRM").
  enum class OffsetEstimate { kWindowMean, kFiltered };
  OffsetEstimate offset_estimate = OffsetEstimate::kFiltered;
  int offset_memory = 10;  // kFiltered: attempts before the evidence is forgotten exponentially
};

enum class PlacementState { kFaultFree, kFaultSafe, kFaulty };
const char* PlacementStateName(PlacementState s);  // "fault-free", "fault-safe", "faulty"

struct PlacementError {
  double x = 0, y = 0, yaw = 0;  // sensed - target, bin frame, metres / radians
};

struct FaultAssessment {
  PlacementState state = PlacementState::kFaultFree;
  double score = 1;  // C
  PlacementError error;
};

// `footprint` is the box's x and y extent as placed (metres).
FaultAssessment AssessPlacement(const FrmParams& params, std::array<double, 2> footprint,
                                const BoxPose& target, const BoxPose& sensed);

struct Offset {
  double x = 0, y = 0, z = 0, yaw = 0;  // added to every commanded target
};

enum class FrmAction { kNext, kRetry, kManualIntervention };
const char* FrmActionName(FrmAction a);  // "next", "retry", "manual_intervention"

struct FrmDecision {
  FrmAction action = FrmAction::kNext;
  FaultAssessment assessment;
  BoxPose command;              // kRetry: where to place the box next
  bool offset_updated = false;  // the window's analysis changed the learned offset
  // Why the offset changed: "threshold", "degradation" (the paper's triggers), "change" (the
  // window contradicts the filtered estimate), "stale" (the filtered estimate moved from the
  // offset by more than its standard error), or "".
  std::string trigger;
};

class FaultRecovery {
 public:
  FaultRecovery(const FrmParams& params, const Offset& learned);

  // The first command for a target: the target corrected by the learned offset.
  BoxPose Command(const BoxPose& target) const;
  // One attempt's outcome: `attempt` counts from 0 for the box's first placement.
  FrmDecision Observe(std::array<double, 2> footprint, const BoxPose& target,
                      const BoxPose& commanded, const BoxPose& sensed, int attempt);

  const Offset& offset() const { return offset_; }
  const FrmParams& params() const { return params_; }

 private:
  struct WindowEntry {
    double score = 1;
    PlacementError error;  // sensed - commanded: the arm's own error
    double dz = 0;         // sensed z - commanded z
  };
  // kFiltered: the offset the estimators give now (their shrunk estimates, negated).
  Offset Filtered() const;

  FrmParams params_;
  Offset offset_;
  std::deque<WindowEntry> window_;
  std::array<BiasEstimator, 4> estimators_;  // x, y, z, yaw: the arm's error (sensed - commanded)
};

}  // namespace jp::exec
