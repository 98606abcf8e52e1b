#include "core/model/solution.h"

namespace jp {

Volume PackedVolume(const PackedBin& bin) {
  Volume v = 0;
  for (const Placement& p : bin.placements) v += VolumeOf(p.size);
  return v;
}

std::int64_t VolumeLowerBound(Volume volume, const Dims& bin_size) {
  const Volume capacity = VolumeOf(bin_size);
  return static_cast<std::int64_t>((volume + capacity - 1) / capacity);
}

double BinUtilization(const Solution& s, std::size_t bin, const Dims& bin_size) {
  return static_cast<double>(PackedVolume(s.bins.at(bin))) /
         static_cast<double>(VolumeOf(bin_size));
}

double TotalUtilization(const Solution& s, const Dims& bin_size) {
  if (s.bins.empty()) return 0;
  Volume v = 0;
  for (const PackedBin& b : s.bins) v += PackedVolume(b);
  return static_cast<double>(v) / (static_cast<double>(VolumeOf(bin_size)) * s.bins.size());
}

}  // namespace jp
