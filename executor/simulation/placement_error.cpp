#include "executor/simulation/placement_error.h"

namespace jp::exec {
namespace {

// A Gaussian draw that is still defined for sigma 0 (an error model without noise).
double Draw(std::mt19937_64& rng, double mean, double sigma) {
  if (sigma <= 0) return mean;
  return std::normal_distribution<double>(mean, sigma)(rng);
}

}  // namespace

PlacementErrorSimulator::PlacementErrorSimulator(const ErrorModel& model, std::uint64_t seed)
    : model_(model), rng_(seed) {}

BoxPose PlacementErrorSimulator::Place(const BoxPose& commanded) {
  // Eq. 1: the corners translated by (eps_x, eps_y), then rotated by theta about the translated
  // centre (p, q). For the base centre that is the centre moved by eps and the yaw turned by
  // theta. Draw order fixed (x, y, yaw) so that a seed gives one sequence.
  const double eps_x = Draw(rng_, model_.bias_x + model_.drift_x * placements_, model_.sigma_x);
  const double eps_y = Draw(rng_, model_.bias_y, model_.sigma_y);
  const double theta = Draw(rng_, model_.bias_yaw, model_.sigma_yaw);
  ++placements_;
  BoxPose placed = commanded;
  placed.x += eps_x;
  placed.y += eps_y;
  placed.yaw += theta;
  return placed;
}

}  // namespace jp::exec
