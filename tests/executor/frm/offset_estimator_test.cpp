#include "executor/frm/offset_estimator.h"

#include <cmath>
#include <deque>
#include <random>

#include <gtest/gtest.h>

namespace jp::exec {
namespace {

constexpr double kMm = 0.001;

// The worked example: a pure bias of 15 mm with +-1 mm of noise, window 4. After the four
// errors 14, 16, 15, 15 mm the mean is the paper's window mean, 15 mm; the sample variance is
// (1 + 1 + 0 + 0) / 3 = 2/3 mm^2, the standard error sqrt(2/3 / 4) = 0.408 mm, and the shrunk
// estimate 15 (1 - 0.1667 / 225) = 14.9889 mm.
TEST(BiasEstimator, PureBiasIsLearnedWithinTheWindow) {
  BiasEstimator e(4, 10);
  EXPECT_FALSE(e.Add(14 * kMm));
  // One error shows no noise: nothing is corrected yet.
  EXPECT_EQ(e.Shrunk(), 0);
  EXPECT_TRUE(std::isinf(e.StandardError()));
  e.Add(16 * kMm);
  EXPECT_NEAR(e.mean(), 15 * kMm, 1e-12);
  EXPECT_NEAR(e.SampleVariance(), 2 * kMm * kMm, 1e-15);  // (1 + 1) / 1
  e.Add(15 * kMm);
  e.Add(15 * kMm);
  EXPECT_NEAR(e.mean(), 15 * kMm, 1e-12);
  EXPECT_NEAR(e.SampleVariance(), 2.0 / 3 * kMm * kMm, 1e-15);
  EXPECT_NEAR(e.StandardError(), std::sqrt(2.0 / 3 / 4) * kMm, 1e-12);
  EXPECT_NEAR(e.Shrunk(), 15 * (1 - (2.0 / 3 / 4) / 225) * kMm, 1e-12);
}

TEST(BiasEstimator, NoiselessBiasIsKeptWhole) {
  BiasEstimator e(4, 10);
  e.Add(-7 * kMm);
  e.Add(-7 * kMm);
  EXPECT_EQ(e.StandardError(), 0);
  EXPECT_DOUBLE_EQ(e.Shrunk(), -7 * kMm);
}

// Symmetric noise with a zero mean shrinks to no correction at all: +3, -3, +3, -3 mm has the
// mean 0; one more +3 gives the mean 0.6 mm against a standard error of
// sqrt(s^2 / 5) = sqrt(10.8 / 5) = 1.47 mm: the data cannot tell it from zero.
TEST(BiasEstimator, SymmetricNoiseGivesNoCorrection) {
  BiasEstimator e(4, 10);
  for (int i = 0; i < 4; ++i) e.Add((i % 2 ? -3 : 3) * kMm);
  EXPECT_NEAR(e.mean(), 0, 1e-15);
  EXPECT_EQ(e.Shrunk(), 0);
  e.Add(3 * kMm);
  EXPECT_NEAR(e.mean(), 0.6 * kMm, 1e-12);
  EXPECT_NEAR(e.SampleVariance(), 10.8 * kMm * kMm, 1e-15);
  EXPECT_EQ(e.Shrunk(), 0);
}

// Zero-mean Gaussian noise (sigma 3 mm, the headline level) over 1000 attempts, past the first
// 20: the paper's window mean of 4 has the standard deviation sigma / 2 = 1.5 mm and wanders
// past 4 mm; the shrunk estimate stays within 2.5 mm (the running mean over 10 has sd about
// sigma / sqrt(19) = 0.69 mm, the shrinkage takes a standard error off, and the change test at
// 4 standard errors rarely restarts from a wild window) and its RMS is under a third of the
// window mean's.
TEST(BiasEstimator, ZeroMeanNoiseStaysNearZero) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0, 3 * kMm);
  BiasEstimator e(4, 10);
  std::deque<double> window;
  double max_shrunk = 0, shrunk_squares = 0, window_squares = 0, max_window = 0;
  int n = 0;
  for (int i = 0; i < 1000; ++i) {
    const double err = noise(rng);
    e.Add(err);
    window.push_back(err);
    if (window.size() > 4) window.pop_front();
    if (i < 20) continue;  // past the first errors, where every estimate is a few draws
    double window_mean = 0;
    for (const double w : window) window_mean += w / 4;
    max_shrunk = std::max(max_shrunk, std::abs(e.Shrunk()));
    max_window = std::max(max_window, std::abs(window_mean));
    shrunk_squares += e.Shrunk() * e.Shrunk();
    window_squares += window_mean * window_mean;
    ++n;
  }
  EXPECT_LT(max_shrunk, 2.5 * kMm);
  EXPECT_GT(max_window, 4 * kMm);  // what the paper's estimate would have applied
  EXPECT_LT(std::sqrt(shrunk_squares / n), std::sqrt(window_squares / n) / 3);
}

// A bias that jumps by 10 mm (a bump) after 30 attempts at 0 (+-1 mm), memory 10: the window
// contradicts the running mean within its four errors and the estimate restarts from it; eight
// errors past the step it is past 7.5 mm, where a running mean with the same memory and no
// restart would be at 10 (1 - 0.9^8) = 5.7 mm.
TEST(BiasEstimator, AStepRestartsFromTheWindow) {
  BiasEstimator e(4, 10);
  for (int i = 0; i < 30; ++i) EXPECT_FALSE(e.Add((i % 2 ? -1 : 1) * kMm));
  bool restarted = false;
  int i = 0;
  for (; i < 4 && !restarted; ++i) restarted = e.Add((10 + (i % 2 ? -1 : 1)) * kMm);
  EXPECT_TRUE(restarted) << "after " << i << " errors past the step";
  for (; i < 8; ++i) e.Add((10 + (i % 2 ? -1 : 1)) * kMm);
  EXPECT_GT(e.Shrunk(), 7.5 * kMm);
  EXPECT_LT(e.Shrunk(), 10.5 * kMm);
}

// Under a drift of 0.05 mm per attempt (the headline's) the memory bounds the lag: the running
// mean of the last ~10 errors is about (10 - 1) / 2 attempts behind, never more than 10.
TEST(BiasEstimator, MemoryBoundsTheLagBehindADrift) {
  BiasEstimator e(4, 10);
  constexpr double kDrift = 0.05 * kMm;
  double bias = 0;
  for (int i = 0; i < 1000; ++i) {
    bias = kDrift * i;
    e.Add(bias);
  }
  EXPECT_GT(e.mean(), bias - 10 * kDrift);
  EXPECT_LE(e.mean(), bias);
}

// The cell's persisted offset seeds the estimate and is kept until two errors show the noise;
// then it counts as one window of evidence.
TEST(BiasEstimator, SeedIsAPriorWorthOneWindow) {
  BiasEstimator e(4, 10);
  e.Seed(5 * kMm);
  EXPECT_DOUBLE_EQ(e.Shrunk(), 5 * kMm);
  e.Add(6 * kMm);
  EXPECT_NEAR(e.Shrunk(), (4 * 5 + 6) / 5.0 * kMm, 1e-12);
  e.Add(5 * kMm);
  EXPECT_NEAR(e.mean(), (4 * 5 + 6 + 5) / 6.0 * kMm, 1e-12);
  EXPECT_GT(e.Shrunk(), 4.9 * kMm);
}

}  // namespace
}  // namespace jp::exec
