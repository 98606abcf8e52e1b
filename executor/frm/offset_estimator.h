// One component (x, y, z or yaw) of the arm's systematic placement error, estimated from the
// errors of every attempt (sensed - commanded) for the FRM's learned offset (docs/executor.md
// "FRM", "Offset estimate"). The paper re-learns the offset as the mean of the last n errors
// (n = the monitoring window), so its estimate carries the noise sigma / sqrt(n) and forgets all
// older evidence; this estimator keeps the evidence:
// - a running mean of the errors, exponentially forgotten beyond `memory` attempts (gain
//   1 / min(t, memory)), and the errors' variance the same way: for the first n errors the mean
//   is exactly the paper's window mean, afterwards it keeps averaging, and the memory bounds its
//   lag behind a drift (about drift x (memory - 1) per attempt);
// - a change test: when the window's mean differs from the running mean by more than
//   kChangeZ standard errors, the bias has moved (a bump, a fast drift, a stale persisted
//   offset) and the estimate restarts from the window (learning as fast as the paper again);
// - shrinkage toward zero (empirical Bayes, positive part): the estimate m with standard error
//   se becomes m (1 - se^2 / m^2)+, so a bias the data cannot tell from zero is not corrected
//   (zero-mean noise leaves the offset near zero) while a clear one (|m| >> se) is kept whole.
#pragma once

#include <deque>

namespace jp::exec {

class BiasEstimator {
 public:
  // A window's mean further than this many standard errors from the running mean restarts it.
  static constexpr double kChangeZ = 4;
  // The noise is the arm's and does not drift: its variance is remembered over this many
  // attempts (at least `memory`), so the standard errors are not noisy themselves.
  static constexpr int kNoiseMemory = 100;

  // window: the FRM's n (>= 1); memory: raised to at least max(window, 2).
  BiasEstimator(int window, int memory);
  // A prior estimate (the cell's persisted offset, negated), worth one window of errors; kept
  // whole until two errors have shown the noise.
  void Seed(double bias);
  // Adds one attempt's error; true when the change test restarted the estimate from the window.
  bool Add(double error);

  double mean() const { return mean_; }  // the running mean (0 before any error or seed)
  // The running mean's standard error; infinite before two errors.
  double StandardError() const;
  // The estimate to correct by: the mean shrunk toward zero, or the seed while the noise is
  // unknown.
  double Shrunk() const;
  int samples() const { return samples_; }  // errors added
  // The errors' sample variance about the running mean (the arm's noise); infinite before two.
  double SampleVariance() const;

 private:
  int window_size_, memory_;
  std::deque<double> window_;  // the last window_size_ errors
  double mean_ = 0;
  double weight_ = 0;                       // the evidence behind mean_, in errors, at most memory_
  double variance_ = 0, noise_weight_ = 0;  // exponentially weighted (population) variance
  int samples_ = 0;
  bool seeded_ = false;
};

}  // namespace jp::exec
