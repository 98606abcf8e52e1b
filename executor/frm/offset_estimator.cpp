#include "executor/frm/offset_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace jp::exec {

BiasEstimator::BiasEstimator(int window, int memory)
    : window_size_(std::max(1, window)), memory_(std::max({memory, window, 2})) {}

void BiasEstimator::Seed(double bias) {
  mean_ = bias;
  variance_ = 0;
  weight_ = window_size_;
  seeded_ = true;
}

bool BiasEstimator::Add(double error) {
  window_.push_back(error);
  while (static_cast<int>(window_.size()) > window_size_) window_.pop_front();
  ++samples_;
  // Welford's update with the gain 1 / weight: the plain mean and (population) variance until
  // `memory` errors, exponential forgetting after. The noise's variance keeps its own weight: a
  // restart moves the mean, not what is known of the noise.
  weight_ = std::min(weight_ + 1, static_cast<double>(memory_));
  noise_weight_ = std::min(noise_weight_ + 1, static_cast<double>(std::max(memory_, kNoiseMemory)));
  const double delta = error - mean_;
  mean_ += delta / weight_;
  const double noise_gain = 1 / noise_weight_;
  variance_ = (1 - noise_gain) * (variance_ + noise_gain * delta * delta);

  // The change test: needs a full window and more evidence than the window holds.
  if (static_cast<int>(window_.size()) < window_size_ || weight_ <= window_size_) return false;
  double window_mean = 0;
  for (const double e : window_) window_mean += e;
  window_mean /= window_size_;
  // The window is part of the running mean's sample: Var(window mean - mean) is
  // s^2 (1/n - 1/N) for a plain mean of N errors.
  const double se_difference = std::sqrt(SampleVariance() * (1.0 / window_size_ - 1 / weight_));
  if (std::abs(window_mean - mean_) <= kChangeZ * se_difference) return false;
  mean_ = window_mean;
  weight_ = window_size_;
  return true;
}

double BiasEstimator::SampleVariance() const {
  if (noise_weight_ < 2) return std::numeric_limits<double>::infinity();
  return variance_ * noise_weight_ / (noise_weight_ - 1);
}

double BiasEstimator::StandardError() const {
  if (samples_ < 2) return std::numeric_limits<double>::infinity();
  return std::sqrt(SampleVariance() / weight_);
}

double BiasEstimator::Shrunk() const {
  if (samples_ < 2) return seeded_ ? mean_ : 0;
  if (mean_ == 0) return 0;
  const double se = StandardError();
  const double keep = 1 - se * se / (mean_ * mean_);
  return keep > 0 ? keep * mean_ : 0;
}

}  // namespace jp::exec
