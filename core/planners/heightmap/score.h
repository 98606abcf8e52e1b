// The heightmap-minimization score (thesis 002, Eq. 2-3, with the ratio stability term of
// Eq. 3-7): c (X + Y) + sum_{i,j} H'_c[i, j] - beta r. Lower is better: near the origin, a low
// heightmap after the placement, and much of the base supported. X, Y are the item's cell
// coordinates and the sum runs over the whole updated container heightmap H'_c (w x h are the
// heightmap's dimensions), in cells (heights divided by the resolution) so that c and beta keep
// the thesis's meaning at any tick size; r = A_contact / A_item (Eq. 3-6).
#pragma once

#include "core/planners/heightmap/height_grid.h"

namespace jp {

struct HeightmapWeights {
  double c = 1;      // Table 3-1
  double beta = 10;  // the ratio stability method's weight
};

// Eq. 3-7 on an updated heightmap (Eq. 2-3 when beta r = 0).
double HeightmapScore(const HeightMatrix& updated, int x, int y, Length resolution, double ratio,
                      const HeightmapWeights& weights);
// The same without building H'_c, for a cuboid of height `height` set at Z over cells
// [x, x+w) x [y, y+h) of `before`, whose cell sum is `before_sum` and footprint sum
// `footprint_sum` (every footprint cell becomes Z + height, Eq. B-2).
double CuboidScore(Length before_sum, Length footprint_sum, int x, int y, int w, int h, Length z,
                   Length height, Length resolution, double ratio, const HeightmapWeights& weights);

}  // namespace jp
