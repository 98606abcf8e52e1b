// The simulated arm's placement error (Jampacker paper Eq. 1, Cell::error_model): a commanded
// box pose becomes the true pose after a Gaussian translation and a rotation about the box's
// vertical axis, around a systematic bias that drifts with every placement. Seeded.
#pragma once

#include <cstdint>
#include <random>

#include "executor/cell/cell.h"
#include "executor/motion/motion_planner.h"

namespace jp::exec {

class PlacementErrorSimulator {
 public:
  PlacementErrorSimulator(const ErrorModel& model, std::uint64_t seed);
  // The pose the box lands in when `commanded` is asked; counts a placement (for the drift).
  BoxPose Place(const BoxPose& commanded);
  int placements() const { return placements_; }

 private:
  ErrorModel model_;
  std::mt19937_64 rng_;
  int placements_ = 0;
};

}  // namespace jp::exec
