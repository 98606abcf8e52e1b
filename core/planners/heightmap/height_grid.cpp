#include "core/planners/heightmap/height_grid.h"

#include <algorithm>
#include <numeric>

namespace jp {

Length LowestCollisionFreeZ(const HeightMatrix& container, const HeightMatrix& bottom, int x,
                            int y) {
  return (container.block(x, y, bottom.rows(), bottom.cols()) - bottom).maxCoeff();
}

void RaiseHeightmap(HeightMatrix& container, const HeightMatrix& top, int x, int y, Length z) {
  auto block = container.block(x, y, top.rows(), top.cols());
  block = block.cwiseMax((top.array() + z).matrix());
}

namespace {

Length CoarsenTo(const Dims& bin, Length resolution, int cells) {
  const Length longer = std::max(bin[0], bin[1]);
  return std::max(resolution, (longer + cells - 1) / cells);
}

}  // namespace

Length AutoResolution(const Dims& bin, const std::vector<Dims>& item_sizes) {
  Length g = std::gcd(bin[0], bin[1]);
  for (const Dims& d : item_sizes) {
    for (Length e : d) g = std::gcd(g, e);
  }
  return CoarsenTo(bin, std::max<Length>(g, 1), kAutoHeightmapCells);
}

HeightGrid::HeightGrid(const Dims& bin, Length resolution)
    : bin_(bin), resolution_(CoarsenTo(bin, std::max<Length>(resolution, 1), kMaxHeightmapCells)) {
  heights_ = HeightMatrix::Zero(CellsFor(bin[0]), CellsFor(bin[1]));
}

Length HeightGrid::LowestZ(int x, int y, int w, int h) const {
  return heights_.block(x, y, w, h).maxCoeff();
}

void HeightGrid::Add(const Box& box) {
  const int x0 = static_cast<int>(box.lo.x / resolution_);
  const int y0 = static_cast<int>(box.lo.y / resolution_);
  const int x1 = std::min(cells(0), CellsFor(box.hi.x));
  const int y1 = std::min(cells(1), CellsFor(box.hi.y));
  if (x0 >= x1 || y0 >= y1) return;
  auto block = heights_.block(x0, y0, x1 - x0, y1 - y0);
  block = block.cwiseMax(box.hi.z);
}

}  // namespace jp
