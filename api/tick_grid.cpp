#include "api/tick_grid.h"

#include <algorithm>
#include <cmath>

namespace jp::api {

namespace {
constexpr double kScales[] = {1, 10, 100, 1000};
constexpr double kRelativeTolerance = 1e-9;

// Out-of-range sizes become kMaxTicks + 1 (which InstanceBuilder rejects) rather than an
// undefined float-to-integer conversion.
Length Clamped(double ticks) {
  return static_cast<Length>(std::min(ticks, static_cast<double>(kMaxTicks) + 1));
}
}  // namespace

bool IsWhole(double v) { return std::fabs(v - std::round(v)) <= kRelativeTolerance * std::fabs(v); }

double ChooseTicksPerUnit(const std::vector<double>& sizes) {
  double largest = 0;
  for (double s : sizes) largest = std::max(largest, s);
  double finest = kScales[0];
  for (double scale : kScales) {
    if (largest * scale > static_cast<double>(kMaxTicks)) break;
    finest = scale;
    if (std::all_of(sizes.begin(), sizes.end(), [&](double s) { return IsWhole(s * scale); })) {
      return scale;
    }
  }
  return finest;
}

Length ItemTicks(double size, double ticks_per_unit) {
  double v = size * ticks_per_unit;
  return Clamped(IsWhole(v) ? std::round(v) : std::ceil(v));
}

Length BinTicks(double size, double ticks_per_unit) {
  double v = size * ticks_per_unit;
  return Clamped(IsWhole(v) ? std::round(v) : std::floor(v));
}

}  // namespace jp::api
