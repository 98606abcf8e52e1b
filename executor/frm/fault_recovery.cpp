// The FRM as the paper's §V / Algorithm 3 specify it; the choices where the paper is vague are
// listed in docs/executor.md, section "FRM".
#include "executor/frm/fault_recovery.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace jp::exec {
namespace {

// A yaw difference of a rectangle: 180 degrees is the same footprint, so (-pi/2, pi/2].
double WrapHalfTurn(double a) {
  a = std::remainder(a, std::numbers::pi);
  return a <= -std::numbers::pi / 2 ? a + std::numbers::pi : a;
}

double Tolerance(const FrmParams& p) { return p.tolerance < 0 ? p.buffer : p.tolerance; }
double Threshold(const FrmParams& p) { return p.threshold < 0 ? 2 * Tolerance(p) : p.threshold; }

// True when all four corners of the sensed footprint (Eq. 1: the box translated, then rotated
// about its centre) lie inside the target's footprint grown by `grow` x d / 2 on each side,
// in the target's frame (axis-aligned there: the plan places yaw 0).
bool InsideRegion(std::array<double, 2> footprint, const BoxPose& target, const BoxPose& sensed,
                  double grow) {
  const double limit_x = footprint[0] / 2 * (1 + grow), limit_y = footprint[1] / 2 * (1 + grow);
  const double rel = sensed.yaw - target.yaw;
  const double c = std::cos(rel), s = std::sin(rel);
  const double ct = std::cos(target.yaw), st = std::sin(target.yaw);
  const double dx = sensed.x - target.x, dy = sensed.y - target.y;
  // The sensed centre in the target's frame.
  const double cx = ct * dx + st * dy, cy = -st * dx + ct * dy;
  constexpr double kSlack = 1e-12;  // a corner exactly on the boundary is inside
  for (const double u : {-1.0, 1.0}) {
    for (const double v : {-1.0, 1.0}) {
      const double px = u * footprint[0] / 2, py = v * footprint[1] / 2;
      const double x = cx + c * px - s * py, y = cy + s * px + c * py;
      if (std::abs(x) > limit_x + kSlack || std::abs(y) > limit_y + kSlack) return false;
    }
  }
  return true;
}

// The mean: the least-squares estimate of a constant bias from the window (a median did no
// better in a trial frm_bench run; docs/executor.md "FRM").
double Mean(const std::vector<double>& v) {
  double sum = 0;
  for (const double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

}  // namespace

const char* PlacementStateName(PlacementState s) {
  switch (s) {
    case PlacementState::kFaultFree: return "fault-free";
    case PlacementState::kFaultSafe: return "fault-safe";
    case PlacementState::kFaulty: return "faulty";
  }
  return "?";
}

const char* FrmActionName(FrmAction a) {
  switch (a) {
    case FrmAction::kNext: return "next";
    case FrmAction::kRetry: return "retry";
    case FrmAction::kManualIntervention: return "manual_intervention";
  }
  return "?";
}

FaultAssessment AssessPlacement(const FrmParams& params, std::array<double, 2> footprint,
                                const BoxPose& target, const BoxPose& sensed) {
  FaultAssessment a;
  a.error = {sensed.x - target.x, sensed.y - target.y, WrapHalfTurn(sensed.yaw - target.yaw)};
  double s_ff = 0, s_fs = 0, s_f = 0;
  if (InsideRegion(footprint, target, sensed, Tolerance(params))) {
    a.state = PlacementState::kFaultFree;
    s_ff = 1;
  } else if (InsideRegion(footprint, target, sensed, Threshold(params))) {
    a.state = PlacementState::kFaultSafe;
    s_fs = 1;
  } else {
    a.state = PlacementState::kFaulty;
    s_f = 1;
  }
  const double penalty = params.p_ff * s_ff + params.p_fs * s_fs + params.p_f * s_f;
  a.score = 1 - params.alpha * penalty;
  return a;
}

namespace {
BiasEstimator MakeEstimator(const FrmParams& p) {
  return BiasEstimator(std::max(1, p.window), p.offset_memory);
}
}  // namespace

FaultRecovery::FaultRecovery(const FrmParams& params, const Offset& learned)
    : params_(params),
      offset_(learned),
      estimators_{MakeEstimator(params), MakeEstimator(params), MakeEstimator(params),
                  MakeEstimator(params)} {
  if (params_.window < 1) params_.window = 1;
  if (params_.max_retries < 0) params_.max_retries = 0;
  // A persisted offset is the prior (the arm's error is its negation); a zero one is a cell
  // that has learned nothing yet.
  if (learned.x != 0 || learned.y != 0 || learned.z != 0 || learned.yaw != 0) {
    estimators_[0].Seed(-learned.x);
    estimators_[1].Seed(-learned.y);
    estimators_[2].Seed(-learned.z);
    estimators_[3].Seed(-learned.yaw);
  }
}

Offset FaultRecovery::Filtered() const {
  return {-estimators_[0].Shrunk(), -estimators_[1].Shrunk(), -estimators_[2].Shrunk(),
          params_.learn_yaw ? -estimators_[3].Shrunk() : 0};
}

BoxPose FaultRecovery::Command(const BoxPose& target) const {
  // Without the FRM the arm is sent to the plan's target (the paper's baseline).
  if (!params_.enabled) return target;
  BoxPose c = target;
  c.x += offset_.x;
  c.y += offset_.y;
  c.z += offset_.z;
  if (params_.learn_yaw) c.yaw += offset_.yaw;
  return c;
}

FrmDecision FaultRecovery::Observe(std::array<double, 2> footprint, const BoxPose& target,
                                   const BoxPose& commanded, const BoxPose& sensed, int attempt) {
  FrmDecision d;
  d.assessment = AssessPlacement(params_, footprint, target, sensed);
  const FaultAssessment& a = d.assessment;

  if (params_.enabled) {
    // The window holds the arm's own error, sensed - commanded: what it did with what it was
    // asked, independent of the offset and the retry corrections already applied.
    WindowEntry entry;
    entry.score = a.score;
    entry.error = {sensed.x - commanded.x, sensed.y - commanded.y,
                   WrapHalfTurn(sensed.yaw - commanded.yaw)};
    entry.dz = sensed.z - commanded.z;
    window_.push_back(entry);
    while (static_cast<int>(window_.size()) > params_.window) window_.pop_front();

    // Consistent degradation over (C_{t-n+1} .. C_t): a full window whose scores never rise
    // and end lower than they began. (The paper's window starts with scores 0, which cannot
    // degrade: the trigger waits for n real scores, as here.)
    bool degrading = static_cast<int>(window_.size()) == params_.window && window_.size() > 1 &&
                     window_.back().score < window_.front().score;
    for (std::size_t i = 1; degrading && i < window_.size(); ++i) {
      if (window_[i].score > window_[i - 1].score) degrading = false;
    }
    const bool below = a.score < params_.score_threshold;
    if (params_.offset_estimate == FrmParams::OffsetEstimate::kFiltered) {
      bool changed = false;
      changed |= estimators_[0].Add(entry.error.x);
      changed |= estimators_[1].Add(entry.error.y);
      changed |= estimators_[2].Add(entry.dz);
      changed |= estimators_[3].Add(entry.error.yaw) && params_.learn_yaw;
      const Offset filtered = Filtered();
      // The offset follows the estimate on the paper's triggers, when the window contradicted
      // it, and when it has moved from the offset by more than it is uncertain (a drift).
      const auto moved = [](double now, double applied, const BiasEstimator& e) {
        return std::abs(now - applied) > e.StandardError();
      };
      const bool stale = moved(filtered.x, offset_.x, estimators_[0]) ||
                         moved(filtered.y, offset_.y, estimators_[1]) ||
                         (params_.learn_yaw && moved(filtered.yaw, offset_.yaw, estimators_[3]));
      if (below || degrading || changed || stale) {
        d.offset_updated = filtered.x != offset_.x || filtered.y != offset_.y ||
                           filtered.z != offset_.z || filtered.yaw != offset_.yaw;
        offset_ = filtered;
        d.trigger = below ? "threshold" : degrading ? "degradation" : changed ? "change" : "stale";
        if (!d.offset_updated) d.trigger.clear();
      }
    } else if (below || degrading) {
      // The arm's offset: the mean of the window's errors, negated (the window's length bounds how
      // stale it is under drift).
      std::vector<double> xs, ys, zs, yaws;
      for (const WindowEntry& e : window_) {
        xs.push_back(-e.error.x);
        ys.push_back(-e.error.y);
        zs.push_back(-e.dz);
        yaws.push_back(-e.error.yaw);
      }
      Offset learned{Mean(xs), Mean(ys), Mean(zs), params_.learn_yaw ? Mean(yaws) : 0};
      offset_ = learned;
      d.offset_updated = true;
      d.trigger = below ? "threshold" : "degradation";
    }
  }

  if (a.state == PlacementState::kFaultFree) {
    d.action = FrmAction::kNext;
    return d;
  }
  if (attempt >= params_.max_retries) {
    // After k retries a fault-safe box stays (safe, within the threshold region); a faulty one
    // needs a person (Algorithm 3, step 12).
    d.action =
        a.state == PlacementState::kFaulty ? FrmAction::kManualIntervention : FrmAction::kNext;
    return d;
  }
  d.action = FrmAction::kRetry;
  if (params_.enabled && !params_.retry_negated_error) {
    // Our variant: the target corrected by the offset the window has just re-learned (the
    // window's mean rather than this one error, which at low bias is mostly noise).
    d.command = Command(target);
  } else if (params_.enabled) {
    // Algorithm 3, step 10: the negated error applied to the command just tried.
    d.command = commanded;
    d.command.x -= a.error.x;
    d.command.y -= a.error.y;
    d.command.yaw -= a.error.yaw;
  } else {
    d.command = target;  // the baseline aims at the plan's target again
  }
  return d;
}

}  // namespace jp::exec
