#include "executor/frm/fault_recovery.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "executor/simulation/placement_error.h"

namespace jp::exec {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// The worked example: a 0.4 m x 0.3 m box at the origin, buffer 10 %. The tolerance region
// (Delta = 0.1) reaches 0.2 x 1.1 = 0.22 m along x and 0.15 x 1.1 = 0.165 m along y from the
// centre; the threshold region (Delta_TH = 0.2) 0.24 m and 0.18 m.
constexpr std::array<double, 2> kFootprint{0.4, 0.3};

FaultAssessment Assess(double dx, double dy, double yaw_deg, FrmParams params = {}) {
  return AssessPlacement(params, kFootprint, BoxPose{}, BoxPose{dx, dy, 0, yaw_deg * kDeg});
}

TEST(AssessPlacement, TranslationAlongXByHand) {
  // 15 mm: the corner at 0.215 <= 0.22: fault-free, C = 1 - 0 = 1.
  EXPECT_EQ(Assess(0.015, 0, 0).state, PlacementState::kFaultFree);
  EXPECT_DOUBLE_EQ(Assess(0.015, 0, 0).score, 1);
  // 20 mm: exactly on the tolerance boundary, still inside.
  EXPECT_EQ(Assess(0.020, 0, 0).state, PlacementState::kFaultFree);
  // 30 mm: 0.23 is past 0.22 but inside 0.24: fault-safe, C = 1 - 0.5 = 0.5.
  EXPECT_EQ(Assess(0.030, 0, 0).state, PlacementState::kFaultSafe);
  EXPECT_DOUBLE_EQ(Assess(0.030, 0, 0).score, 0.5);
  // 50 mm: 0.25 > 0.24: faulty, C = 1 - 1 = 0.
  EXPECT_EQ(Assess(-0.050, 0, 0).state, PlacementState::kFaulty);
  EXPECT_DOUBLE_EQ(Assess(-0.050, 0, 0).score, 0);
  EXPECT_NEAR(Assess(-0.050, 0, 0).error.x, -0.050, 1e-15);
}

TEST(AssessPlacement, TranslationAlongYUsesTheYDimension) {
  // y: 15 mm tolerance, 30 mm threshold (10 % and 20 % of 0.3 m over two sides).
  EXPECT_EQ(Assess(0, 0.014, 0).state, PlacementState::kFaultFree);
  EXPECT_EQ(Assess(0, -0.016, 0).state, PlacementState::kFaultSafe);
  EXPECT_EQ(Assess(0, 0.031, 0).state, PlacementState::kFaulty);
}

TEST(AssessPlacement, RotationMovesTheCornersOut) {
  // 3 deg: the corner (0.2, 0.15) turns to x = 0.2 cos 3 + 0.15 sin 3 = 0.20758,
  // y = 0.2 sin 3 + 0.15 cos 3 = 0.16026 <= 0.165: fault-free.
  EXPECT_EQ(Assess(0, 0, 3).state, PlacementState::kFaultFree);
  // 5 deg: y = 0.2 sin 5 + 0.15 cos 5 = 0.16686 > 0.165 (and <= 0.18): fault-safe.
  EXPECT_EQ(Assess(0, 0, 5).state, PlacementState::kFaultSafe);
  EXPECT_EQ(Assess(0, 0, -5).state, PlacementState::kFaultSafe);
  // 12 deg: y = 0.2 sin 12 + 0.15 cos 12 = 0.18830 > 0.18: faulty.
  EXPECT_EQ(Assess(0, 0, 12).state, PlacementState::kFaulty);
  // Translation then rotation (Eq. 1): 10 mm and 3 deg put the corner at 0.21758: fault-free;
  // 15 mm and 3 deg at 0.22258: fault-safe, though neither error alone would be.
  EXPECT_EQ(Assess(0.010, 0, 3).state, PlacementState::kFaultFree);
  EXPECT_EQ(Assess(0.015, 0, 3).state, PlacementState::kFaultSafe);
  // A half turn is the same footprint: the yaw error wraps to (-90, 90] degrees.
  EXPECT_EQ(Assess(0, 0, 180).state, PlacementState::kFaultFree);
  EXPECT_NEAR(Assess(0, 0, 183).error.yaw, 3 * kDeg, 1e-12);
}

TEST(AssessPlacement, ExplicitRegionsAndPenalties) {
  FrmParams p;
  p.tolerance = 0.05;  // 10 mm along x
  p.threshold = 0.30;  // 60 mm
  p.p_fs = 0.2;
  p.alpha = 2;
  EXPECT_EQ(Assess(0.011, 0, 0, p).state, PlacementState::kFaultSafe);
  EXPECT_DOUBLE_EQ(Assess(0.011, 0, 0, p).score, 1 - 2 * 0.2);
  EXPECT_EQ(Assess(0.055, 0, 0, p).state, PlacementState::kFaultSafe);
  EXPECT_EQ(Assess(0.065, 0, 0, p).state, PlacementState::kFaulty);
  EXPECT_DOUBLE_EQ(Assess(0.065, 0, 0, p).score, -1);
}

BoxPose Plus(BoxPose p, double dx, double dy, double dyaw = 0) {
  p.x += dx;
  p.y += dy;
  p.yaw += dyaw;
  return p;
}

// The FRM as the paper specifies it: the offset is the window's mean error, a retry negates
// the error (Algorithm 3, step 10).
FrmParams Paper() {
  FrmParams p;
  p.offset_estimate = FrmParams::OffsetEstimate::kWindowMean;
  p.retry_negated_error = true;
  return p;
}

TEST(FaultRecovery, FaultSafeIsRectifiedWithTheNegatedError) {
  FaultRecovery frm(Paper(), Offset{});
  const BoxPose target{1, 2, 0.5, 0};
  const BoxPose command = frm.Command(target);
  EXPECT_DOUBLE_EQ(command.x, 1);
  const FrmDecision d = frm.Observe(kFootprint, target, command, Plus(target, 0.03, 0.004), 0);
  EXPECT_EQ(d.assessment.state, PlacementState::kFaultSafe);
  ASSERT_EQ(d.action, FrmAction::kRetry);
  EXPECT_NEAR(d.command.x, 1 - 0.03, 1e-12);
  EXPECT_NEAR(d.command.y, 2 - 0.004, 1e-12);
  // C = 0.5 < C_th = 0.75: the threshold trigger; the window holds one error.
  EXPECT_TRUE(d.offset_updated);
  EXPECT_EQ(d.trigger, "threshold");
  EXPECT_NEAR(frm.offset().x, -0.03, 1e-12);
  EXPECT_NEAR(frm.offset().y, -0.004, 1e-12);
}

// Our variant: the retry aims at the target plus the re-learned offset (the window's mean).
TEST(FaultRecovery, RetryWithTheRelearnedOffset) {
  FrmParams p = Paper();
  p.retry_negated_error = false;
  p.window = 2;
  FaultRecovery frm(p, Offset{});
  const BoxPose target{1, 2, 0.5, 0};
  frm.Observe(kFootprint, target, target, Plus(target, 0.01, 0), 0);  // fault-free
  const FrmDecision d = frm.Observe(kFootprint, target, target, Plus(target, 0.03, 0.004), 0);
  ASSERT_EQ(d.action, FrmAction::kRetry);
  EXPECT_NEAR(d.command.x, 1 - 0.02, 1e-12);  // the mean of 10 and 30 mm, not 30 mm
  EXPECT_NEAR(d.command.y, 2 - 0.002, 1e-12);
  EXPECT_DOUBLE_EQ(d.command.z, 0.5);
}

// The defaults: one error shows no noise, so the first fault's retry aims at the target; the
// second error (30 and 31 mm: s^2 = 0.5 mm^2, standard error 0.5 mm) makes the bias clear and
// the retry aims at the target minus the estimated systematic error, 30.5 mm shrunk by
// 1 - 0.25 / 930 (30.49 mm).
TEST(FaultRecovery, DefaultRetryNegatesTheEstimatedSystematicError) {
  FaultRecovery frm(FrmParams{}, Offset{});
  const BoxPose target{1, 2, 0.5, 0};
  FrmDecision d = frm.Observe(kFootprint, target, target, Plus(target, 0.030, 0), 0);
  ASSERT_EQ(d.action, FrmAction::kRetry);
  EXPECT_FALSE(d.offset_updated);
  EXPECT_DOUBLE_EQ(d.command.x, 1);
  d = frm.Observe(kFootprint, target, d.command, Plus(target, 0.031, 0), 1);
  ASSERT_EQ(d.action, FrmAction::kRetry);
  EXPECT_TRUE(d.offset_updated);
  EXPECT_EQ(d.trigger, "threshold");
  EXPECT_NEAR(d.command.x, 1 - 0.0305 * (1 - 0.25 / 930.25), 1e-9);
  EXPECT_NEAR(frm.offset().x, -0.0305 * (1 - 0.25 / 930.25), 1e-9);
  EXPECT_DOUBLE_EQ(d.command.y, 2);  // no y error: nothing to correct
}

// Zero-mean noise at the headline level (sigma 3 mm, 1.5 deg; no bias, no drift) over 300
// boxes, past the first 20: the default offset stays within 2 mm and 0.75 deg of zero, where
// the paper's window mean moves it by more than 3 mm.
TEST(FaultRecovery, DefaultOffsetIgnoresZeroMeanNoise) {
  ErrorModel model;
  model.bias_x = model.bias_y = model.bias_yaw = model.drift_x = 0;
  const std::array<double, 2> footprint{0.25, 0.25};
  const auto run = [&](const FrmParams& params, double* max_xy, double* max_yaw) {
    PlacementErrorSimulator arm(model, 3);
    FaultRecovery frm(params, Offset{});
    *max_xy = *max_yaw = 0;
    for (int box = 0; box < 300; ++box) {
      const BoxPose target{0.5, 0.5, 0, 0};
      BoxPose command = frm.Command(target);
      for (int attempt = 0;; ++attempt) {
        const FrmDecision d = frm.Observe(footprint, target, command, arm.Place(command), attempt);
        if (box >= 20) {  // past the first boxes, where every estimate is a few draws
          *max_xy = std::max({*max_xy, std::abs(frm.offset().x), std::abs(frm.offset().y)});
          *max_yaw = std::max(*max_yaw, std::abs(frm.offset().yaw));
        }
        if (d.action != FrmAction::kRetry) break;
        command = d.command;
      }
    }
  };
  double max_xy = 0, max_yaw = 0;
  run(FrmParams{}, &max_xy, &max_yaw);
  EXPECT_LT(max_xy, 0.002);
  EXPECT_LT(max_yaw, 0.75 * kDeg);
  run(Paper(), &max_xy, &max_yaw);
  EXPECT_GT(max_xy, 0.003);
}

TEST(FaultRecovery, FaultFreeGoesOnAndLearnsNothing) {
  FaultRecovery frm(FrmParams{}, Offset{});
  const BoxPose target{1, 2, 0, 0};
  const FrmDecision d = frm.Observe(kFootprint, target, target, Plus(target, 0.01, 0), 0);
  EXPECT_EQ(d.action, FrmAction::kNext);
  EXPECT_FALSE(d.offset_updated);
  EXPECT_EQ(frm.offset().x, 0);
}

TEST(FaultRecovery, OffsetIsTheNegatedMeanOfTheWindow) {
  FrmParams p = Paper();
  p.window = 2;
  FaultRecovery frm(p, Offset{});
  const BoxPose target{};
  // Fault-free (no trigger), then fault-safe: the window's errors 10 mm and 30 mm.
  frm.Observe(kFootprint, target, target, Plus(target, 0.010, 0, 1 * kDeg), 0);
  const FrmDecision d = frm.Observe(kFootprint, target, target, Plus(target, 0.030, 0), 0);
  ASSERT_TRUE(d.offset_updated);
  EXPECT_NEAR(frm.offset().x, -0.020, 1e-12);
  EXPECT_NEAR(frm.offset().yaw, -0.5 * kDeg, 1e-12);
  // The next command carries the offset.
  EXPECT_NEAR(frm.Command(BoxPose{1, 0, 0, 0}).x, 0.98, 1e-12);
  EXPECT_NEAR(frm.Command(BoxPose{1, 0, 0, 0}).yaw, -0.5 * kDeg, 1e-12);
}

TEST(FaultRecovery, ConsistentDegradationTriggersAboveTheThreshold) {
  FrmParams p = Paper();
  p.window = 3;
  p.score_threshold = 0.25;  // fault-safe (0.5) no longer trips the threshold
  const BoxPose target{};
  const BoxPose safe = Plus(target, 0.03, 0);
  {
    FaultRecovery frm(p, Offset{});
    EXPECT_FALSE(frm.Observe(kFootprint, target, target, target, 0).offset_updated);  // 1
    EXPECT_FALSE(frm.Observe(kFootprint, target, target, safe, 0).offset_updated);    // 0.5
    const FrmDecision d = frm.Observe(kFootprint, target, target, safe, 1);           // 0.5
    EXPECT_TRUE(d.offset_updated);  // 1, 0.5, 0.5: never rising, lower at the end
    EXPECT_EQ(d.trigger, "degradation");
    EXPECT_NEAR(frm.offset().x, -0.02, 1e-12);
  }
  {
    FaultRecovery frm(p, Offset{});  // 0.5, 1, 0.5: not consistent
    frm.Observe(kFootprint, target, target, safe, 0);
    frm.Observe(kFootprint, target, target, target, 0);
    EXPECT_FALSE(frm.Observe(kFootprint, target, target, safe, 0).offset_updated);
  }
  {
    FaultRecovery frm(p, Offset{});  // 1, 1, 1: no degradation
    for (int i = 0; i < 3; ++i) {
      EXPECT_FALSE(frm.Observe(kFootprint, target, target, target, 0).offset_updated);
    }
  }
}

TEST(FaultRecovery, ManualInterventionAfterKRetries) {
  FrmParams p;
  p.max_retries = 3;
  FaultRecovery frm(p, Offset{});
  const BoxPose target{};
  for (int attempt = 0; attempt <= 3; ++attempt) {
    // The box always lands 60 mm off, whatever is asked: faulty every time.
    const FrmDecision d =
        frm.Observe(kFootprint, target, frm.Command(target), Plus(target, 0.06, 0), attempt);
    EXPECT_EQ(d.action, attempt < 3 ? FrmAction::kRetry : FrmAction::kManualIntervention)
        << attempt;
  }
  // Fault-safe after k retries stays where it is.
  const FrmDecision d = frm.Observe(kFootprint, target, target, Plus(target, 0.03, 0), 3);
  EXPECT_EQ(d.action, FrmAction::kNext);
}

TEST(FaultRecovery, DisabledRetriesTheTargetAndLearnsNothing) {
  FrmParams p;
  p.enabled = false;
  const Offset initial{0.001, 0, 0, 0};
  FaultRecovery frm(p, initial);
  const BoxPose target{1, 1, 0, 0};
  EXPECT_DOUBLE_EQ(frm.Command(target).x, 1);  // the plan's target, no offset
  for (int attempt = 0; attempt < 3; ++attempt) {
    const FrmDecision d = frm.Observe(kFootprint, target, target, Plus(target, 0.03, 0), attempt);
    EXPECT_EQ(d.action, FrmAction::kRetry);
    EXPECT_FALSE(d.offset_updated);
    EXPECT_DOUBLE_EQ(d.command.x, 1);
  }
  EXPECT_DOUBLE_EQ(frm.offset().x, 0.001);
}

// The arm of a simulated cell with a constant bias of (15, -8) mm and 1 mm noise: beyond the
// 10 mm tolerance of a 0.2 m box, so the first box is rectified; the learned offset then cancels
// the bias and the later boxes land fault-free at the first attempt.
TEST(FaultRecovery, LearnedOffsetConvergesOnAConstantBias) {
  ErrorModel model;
  model.sigma_x = model.sigma_y = 0.001;
  model.sigma_yaw = 0.1 * kDeg;
  model.bias_x = 0.015;
  model.bias_y = -0.008;
  model.bias_yaw = 1 * kDeg;
  model.drift_x = 0;
  PlacementErrorSimulator arm(model, 7);
  FaultRecovery frm(FrmParams{}, Offset{});
  const std::array<double, 2> footprint{0.2, 0.2};
  int retries_first_box = 0, retries_later = 0;
  for (int box = 0; box < 40; ++box) {
    const BoxPose target{0.1 + 0.25 * (box % 4), 0.1, 0, 0};
    BoxPose command = frm.Command(target);
    for (int attempt = 0;; ++attempt) {
      const FrmDecision d = frm.Observe(footprint, target, command, arm.Place(command), attempt);
      if (d.action != FrmAction::kRetry) break;
      (box == 0 ? retries_first_box : retries_later) += 1;
      command = d.command;
    }
  }
  EXPECT_GE(retries_first_box, 1);
  EXPECT_LE(retries_later, 1);
  EXPECT_NEAR(frm.offset().x, -0.015, 0.002);
  EXPECT_NEAR(frm.offset().y, 0.008, 0.002);
  EXPECT_NEAR(frm.offset().yaw, -1 * kDeg, 0.2 * kDeg);

  // Without the FRM the same arm needs a retry for nearly every box.
  FrmParams off;
  off.enabled = false;
  PlacementErrorSimulator same_arm(model, 7);
  FaultRecovery baseline(off, Offset{});
  int baseline_retries = 0;
  for (int box = 0; box < 40; ++box) {
    const BoxPose target{0.1, 0.1, 0, 0};
    BoxPose command = baseline.Command(target);
    for (int attempt = 0;; ++attempt) {
      const FrmDecision d =
          baseline.Observe(footprint, target, command, same_arm.Place(command), attempt);
      if (d.action != FrmAction::kRetry) break;
      ++baseline_retries;
      command = d.command;
    }
  }
  EXPECT_GE(baseline_retries, 100);  // 3 retries for each box: the bias never goes away
}

TEST(FaultRecovery, Names) {
  EXPECT_STREQ(PlacementStateName(PlacementState::kFaultSafe), "fault-safe");
  EXPECT_STREQ(FrmActionName(FrmAction::kManualIntervention), "manual_intervention");
}

}  // namespace
}  // namespace jp::exec
