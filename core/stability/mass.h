// The masses every stability rule uses (planners, checker, simulation alike).
#pragma once

#include <vector>

#include "core/model/instance.h"

namespace jp {

// kg per unit of each item type: its weight; for weight 0 (unknown), its volume at the mean
// density of the order's weighed units, or, if none is weighed, at 1 kg per volume of the
// order's largest item type (uniform density). Always > 0.
std::vector<double> StabilityMasses(const Instance& instance);

}  // namespace jp
