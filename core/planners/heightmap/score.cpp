#include "core/planners/heightmap/score.h"

namespace jp {

double HeightmapScore(const HeightMatrix& updated, int x, int y, Length resolution, double ratio,
                      const HeightmapWeights& weights) {
  const double sum = static_cast<double>(updated.sum()) / static_cast<double>(resolution);
  return weights.c * (x + y) + sum - weights.beta * ratio;
}

double CuboidScore(Length before_sum, Length footprint_sum, int x, int y, int w, int h, Length z,
                   Length height, Length resolution, double ratio,
                   const HeightmapWeights& weights) {
  const Length after = before_sum - footprint_sum + Length{w} * h * (z + height);
  const double sum = static_cast<double>(after) / static_cast<double>(resolution);
  return weights.c * (x + y) + sum - weights.beta * ratio;
}

}  // namespace jp
