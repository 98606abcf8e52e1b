#include "core/stability/cog_window.h"

#include <algorithm>

namespace jp {

namespace {

// CoG of the first `count` placements in sequence order (`order` indexes placements).
struct Moments {
  double mass = 0, x = 0, y = 0, z = 0;
  Length top = 0;
  void Add(const Placement& p, double m) {
    mass += m;
    x += m * (static_cast<double>(p.position.x) + 0.5 * static_cast<double>(p.size[0]));
    y += m * (static_cast<double>(p.position.y) + 0.5 * static_cast<double>(p.size[1]));
    z += m * (static_cast<double>(p.position.z) + 0.5 * static_cast<double>(p.size[2]));
    top = std::max(top, p.position.z + p.size[2]);
  }
  std::array<double, 3> Cog() const {
    if (mass <= 0) return {0, 0, 0};
    return {x / mass, y / mass, z / mass};
  }
};

Moments Of(const std::vector<Placement>& placements, const std::vector<double>& masses) {
  Moments m;
  for (const Placement& p : placements) m.Add(p, masses[p.item]);
  return m;
}

void Mirror(std::vector<Placement>& placements, int axis, Length extent) {
  for (Placement& p : placements) {
    Length& at = axis == 0 ? p.position.x : p.position.y;
    at = extent - at - p.size[axis];
  }
}

}  // namespace

bool InsideCogWindow(const CogWindow& w, const std::array<double, 3>& cog, Length load_height) {
  return cog[0] >= static_cast<double>(w.x_lo) && cog[0] <= static_cast<double>(w.x_hi) &&
         cog[1] >= static_cast<double>(w.y_lo) && cog[1] <= static_cast<double>(w.y_hi) &&
         cog[2] <= w.max_height_fraction * static_cast<double>(load_height);
}

CogWindowFit FitCogWindow(const Instance& instance, const std::vector<double>& masses,
                          PackedBin& bin) {
  CogWindowFit fit;
  const std::optional<CogWindow>& window = instance.bin().cog_window;
  if (!window || bin.placements.empty()) return fit;
  const Dims& size = instance.bin().size;
  auto inside = [&](const std::vector<Placement>& ps) {
    const Moments m = Of(ps, masses);
    return InsideCogWindow(*window, m.Cog(), m.top);
  };
  for (int flips = 0; flips < 4; ++flips) {
    std::vector<Placement> candidate = bin.placements;
    if (flips & 1) Mirror(candidate, 0, size[0]);
    if (flips & 2) Mirror(candidate, 1, size[1]);
    if (inside(candidate)) {
      bin.placements = std::move(candidate);
      fit.mirrored_x = flips & 1;
      fit.mirrored_y = flips & 2;
      return fit;
    }
  }
  // No mirror image fits: the longest prefix of the sequence that does (possibly none).
  std::vector<Placement> in_sequence = bin.placements;
  std::sort(in_sequence.begin(), in_sequence.end(),
            [](const Placement& a, const Placement& b) { return a.sequence < b.sequence; });
  Moments prefix;
  std::size_t keep = 0;
  for (std::size_t k = 0; k < in_sequence.size(); ++k) {
    prefix.Add(in_sequence[k], masses[in_sequence[k].item]);
    if (InsideCogWindow(*window, prefix.Cog(), prefix.top)) keep = k + 1;
  }
  fit.removed.assign(in_sequence.begin() + static_cast<std::ptrdiff_t>(keep), in_sequence.end());
  in_sequence.resize(keep);
  bin.placements = std::move(in_sequence);
  return fit;
}

}  // namespace jp
