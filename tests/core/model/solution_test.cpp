// Figures derived from a plan: packed volume, the volume lower bound, utilization.
#include "core/model/solution.h"

#include <cstdint>

#include <gtest/gtest.h>

namespace jp {
namespace {

Placement Sized(Dims size) {
  Placement p;
  p.size = size;
  return p;
}

TEST(Solution, PackedVolumeSumsThePlacedSizes) {
  PackedBin bin;
  bin.placements.push_back(Sized({2, 3, 4}));
  bin.placements.push_back(Sized({1, 1, 2}));
  EXPECT_EQ(static_cast<std::int64_t>(PackedVolume(bin)), 26);
  EXPECT_EQ(static_cast<std::int64_t>(PackedVolume(PackedBin{})), 0);
}

TEST(Solution, VolumeLowerBoundRoundsUp) {
  EXPECT_EQ(VolumeLowerBound(0, {10, 10, 10}), 0);
  EXPECT_EQ(VolumeLowerBound(1000, {10, 10, 10}), 1);
  EXPECT_EQ(VolumeLowerBound(1001, {10, 10, 10}), 2);
}

TEST(Solution, Utilization) {
  Solution s;
  EXPECT_EQ(TotalUtilization(s, {10, 10, 10}), 0);  // no bins
  s.bins.resize(2);
  s.bins[0].placements.push_back(Sized({10, 10, 5}));
  s.bins[1].placements.push_back(Sized({10, 10, 1}));
  EXPECT_DOUBLE_EQ(BinUtilization(s, 0, {10, 10, 10}), 0.5);
  EXPECT_DOUBLE_EQ(BinUtilization(s, 1, {10, 10, 10}), 0.1);
  EXPECT_DOUBLE_EQ(TotalUtilization(s, {10, 10, 10}), 0.3);
}

}  // namespace
}  // namespace jp
