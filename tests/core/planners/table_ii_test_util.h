// The paper's worked example (Agarwal et al., Table II and Fig. 4) as an instance, shared by
// the planner tests that pack it: bin 10x10x10, items (4,4,8), (8,4,4), (4,8,4) in that order,
// fixed orientation, no support rule.
#pragma once

#include <utility>

#include <gtest/gtest.h>

#include "core/model/instance.h"
#include "core/model/solution.h"

namespace jp {

inline Instance TableIIInstance() {
  InstanceBuilder b;
  b.SetBin({{10, 10, 10}});
  b.AddItem({"red", {4, 4, 8}, 1, 0, Rotation::kNone});
  b.AddItem({"blue", {8, 4, 4}, 1, 0, Rotation::kNone});
  b.AddItem({"green", {4, 8, 4}, 1, 0, Rotation::kNone});
  b.SetOptions({.min_support = 0.0, .sort_items = false});
  Result<Instance> in = std::move(b).Build();
  EXPECT_TRUE(in.ok()) << in.status().ToString();
  return std::move(in).value();
}

inline Point PositionOf(const PackedBin& bin, int item) {
  for (const Placement& p : bin.placements) {
    if (p.item == item) return p.position;
  }
  ADD_FAILURE() << "item " << item << " not in bin";
  return {};
}

}  // namespace jp
