// The perception module of a simulated cell: a top-down depth image of the bin rendered from the
// true box poses (with depth noise), and the pose of one placed box recovered from it with OpenCV
// (threshold on its top height, contours, minAreaRect; yaw normalised against the expected pose,
// minding OpenCV >= 4.5.1's angle convention). Not the simulator's truth: what a camera sees.
// OpenCV headers stay in the .cpp.
#pragma once

#include <cstdint>

#include "core/model/status.h"
#include "executor/motion/motion_planner.h"

namespace jp::exec {

struct TopDownCamera {
  double pixel = 0.001;         // m per pixel on the bin floor
  double depth_noise = 0.0005;  // m, Gaussian per pixel
  double margin = 0.05;         // m of floor imaged beyond the bin on each side
};

// `truth` holds every box in the bin with its true pose; `index` the one to sense, `expected`
// its commanded pose (for the yaw's quarter-turn ambiguity and to pick the right blob).
// kNotFound when no blob of about the box's size is near `expected` (the box fell off).
Result<BoxPose> SenseBox(const Scene& truth, int index, const BoxPose& expected,
                         const TopDownCamera& camera, std::uint64_t noise_seed);

}  // namespace jp::exec
