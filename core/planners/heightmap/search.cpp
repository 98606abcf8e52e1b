#include "core/planners/heightmap/search.h"

#include <algorithm>
#include <tuple>

namespace jp {

HeightmapBin NewHeightmapBin(const BinType& bin, Length resolution,
                             const StabilityContext* stability, double buffer) {
  return {HeightGrid(bin.size, resolution), BinContents(DeckOf(bin)), BinStability(stability),
          buffer};
}

Box ReservationIn(const HeightmapBin& bin, const Box& box) {
  return bin.buffer > 0 ? ReservationOf(box, bin.buffer) : box;
}

void PlaceInHeightmapBin(HeightmapBin& bin, const Box& box, int item, double weight) {
  const Box reservation = ReservationIn(bin, box);
  bin.grid.Add(reservation);  // the next reservation's Z: above this one's margin too
  bin.contents.Add(box, weight, reservation);
  bin.stability.Add(box, item);
}

std::vector<std::vector<Dims>> OrientationSets(const ItemType& item) {
  const std::vector<Dims> all = AllowedOrientations(item);
  std::vector<Dims> upright;
  for (const Dims& d : all) {
    if (d[2] == item.size[2]) upright.push_back(d);
  }
  // allowed_vertical may forbid the given height: then all allowed ones at once.
  std::vector<std::vector<Dims>> sets;
  if (!upright.empty()) sets.push_back(upright);
  if (all.size() > upright.size()) sets.push_back(all);
  return sets;
}

namespace {

struct Candidate {
  double score;
  Point at;
  int orientation;
  double support;
  auto Key() const { return std::tuple(score, at.z, at.y, at.x, orientation); }
};

// Summed-area table: S(i, j) = sum of H over [0, i) x [0, j).
HeightMatrix SummedArea(const HeightMatrix& h) {
  HeightMatrix s = HeightMatrix::Zero(h.rows() + 1, h.cols() + 1);
  for (Eigen::Index i = 0; i < h.rows(); ++i) {
    for (Eigen::Index j = 0; j < h.cols(); ++j) {
      s(i + 1, j + 1) = h(i, j) + s(i, j + 1) + s(i + 1, j) - s(i, j);
    }
  }
  return s;
}

}  // namespace

std::optional<PlacementCandidate> PackOneItem(const HeightmapBin& bin,
                                              std::span<const Dims> orientations, int item,
                                              double weight, const HeightmapRules& rules) {
  bool out_of_time = false;
  return PackOneItem(bin, orientations, item, weight, rules,
                     std::chrono::steady_clock::time_point::max(), out_of_time);
}

std::optional<PlacementCandidate> PackOneItem(const HeightmapBin& bin,
                                              std::span<const Dims> orientations, int item,
                                              double weight, const HeightmapRules& rules,
                                              std::chrono::steady_clock::time_point deadline,
                                              bool& out_of_time) {
  out_of_time = false;
  if (bin.contents.weight() + weight > rules.max_weight) return std::nullopt;
  const bool timed = deadline != std::chrono::steady_clock::time_point::max();
  const HeightGrid& grid = bin.grid;
  const HeightMatrix& heights = grid.heights();
  const Length resolution = grid.resolution();
  const Length before_sum = heights.sum();
  const HeightMatrix area = SummedArea(heights);
  std::vector<Candidate> candidates;
  for (std::size_t o = 0; o < orientations.size(); ++o) {
    const Dims& real = orientations[o];
    // The grid places the reservation d; the real box sits at `offset` inside it.
    const Dims d = bin.buffer > 0 ? ReservedSize(real, bin.buffer) : real;
    const Point offset = bin.buffer > 0 ? ReservationOffset(real, bin.buffer) : Point{0, 0, 0};
    const int nx = grid.Positions(0, d[0]), ny = grid.Positions(1, d[1]);
    if (nx == 0 || ny == 0 || d[2] > grid.bin()[2]) continue;
    const int w = std::min(grid.CellsFor(d[0]), grid.cells(0));
    const int h = std::min(grid.CellsFor(d[1]), grid.cells(1));
    // Eq. B-1 at every position as a separable running maximum: along x, then along y.
    HeightMatrix along_x(nx, grid.cells(1));
    for (int i = 0; i < nx; ++i) along_x.row(i) = heights.middleRows(i, w).colwise().maxCoeff();
    for (int i = 0; i < nx; ++i) {
      if (timed && std::chrono::steady_clock::now() > deadline) {
        out_of_time = true;
        return std::nullopt;
      }
      for (int j = 0; j < ny; ++j) {
        const Length z = along_x.row(i).segment(j, h).maxCoeff();
        if (z + d[2] > grid.bin()[2]) continue;
        const Point at{i * resolution + offset.x, j * resolution + offset.y, z};
        const double support = bin.contents.SupportFraction(BoxAt(at, real));
        if (support < rules.min_support) continue;
        const Length footprint = area(i + w, j + h) - area(i, j + h) - area(i + w, j) + area(i, j);
        const double score = CuboidScore(before_sum, footprint, i, j, w, h, z, d[2], resolution,
                                         support, rules.weights);
        candidates.push_back({score, at, static_cast<int>(o), support});
      }
    }
  }
  const std::size_t checked =
      std::min(candidates.size(), static_cast<std::size_t>(std::max(rules.candidates, 1)));
  std::partial_sort(candidates.begin(), candidates.begin() + checked, candidates.end(),
                    [](const Candidate& a, const Candidate& b) { return a.Key() < b.Key(); });
  for (std::size_t k = 0; k < checked; ++k) {
    const Candidate& c = candidates[k];
    const Dims& d = orientations[c.orientation];
    const Box box = BoxAt(c.at, d);
    // The grid is conservative, so this never rejects; it keeps "never overlaps" local.
    if (bin.contents.Collides(ReservationIn(bin, box))) continue;
    if (!bin.stability.Admits(box, item)) continue;
    return PlacementCandidate{c.at, d, c.support};
  }
  return std::nullopt;
}

std::optional<PlacementCandidate> PackWithFallback(const HeightmapBin& bin,
                                                   const std::vector<std::vector<Dims>>& sets,
                                                   int item, double weight,
                                                   const HeightmapRules& rules) {
  bool out_of_time = false;
  return PackWithFallback(bin, sets, item, weight, rules,
                          std::chrono::steady_clock::time_point::max(), out_of_time);
}

std::optional<PlacementCandidate> PackWithFallback(const HeightmapBin& bin,
                                                   const std::vector<std::vector<Dims>>& sets,
                                                   int item, double weight,
                                                   const HeightmapRules& rules,
                                                   std::chrono::steady_clock::time_point deadline,
                                                   bool& out_of_time) {
  out_of_time = false;
  for (const std::vector<Dims>& set : sets) {
    if (auto p = PackOneItem(bin, set, item, weight, rules, deadline, out_of_time)) return p;
    if (out_of_time) return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace jp
