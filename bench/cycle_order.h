// The cycle benchmark's plan (bench/cycle_bench.cpp; docs/benchmarks.md, "Cycle"): a fixed
// 50-carton mixed order (five SKUs, upright) on a 1200 x 800 pallet stacked at most `height`
// mm, planned by jp::Optimize (Jampack). Shared with the test that runs its moves through the
// independent trajectory checker (tests/executor/motion/arm_motion_planner_test.cpp).
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "core/optimize.h"
#include "executor/motion/motion_planner.h"

namespace jp {

struct CycleSku {
  Length x, y, z;
  int quantity;
};
// 50 cartons, 0.74 m^3 (64 % of a 1200 x 800 x 1200 stack).
inline constexpr CycleSku kCycleOrder[] = {{400, 300, 250, 8},
                                           {300, 200, 200, 16},
                                           {400, 200, 150, 12},
                                           {300, 300, 240, 6},
                                           {200, 150, 120, 8}};

inline Result<Solution> PlanCyclePallet(Length height) {
  BinType bin;
  bin.size = {1200, 800, height};  // mm as ticks
  bin.kind = BinKind::kPallet;
  InstanceBuilder b;
  b.SetBin(bin);
  int k = 0;
  for (const CycleSku& s : kCycleOrder) {
    ItemType item;
    item.sku = "C" + std::to_string(k++);
    item.size = {s.x, s.y, s.z};
    item.quantity = s.quantity;
    item.rotation = Rotation::kUpright;
    b.AddItem(item);
  }
  auto instance = std::move(b).Build();
  if (!instance.ok()) return instance.status();
  Params params;
  params.planner = Planner::kJampack;
  return Optimize(*instance, params);
}

// A bin's placements in their sequence as boxes in the bin frame (metres; base centre, yaw 0).
inline std::vector<exec::SceneBox> CycleBoxes(std::vector<Placement> placements) {
  std::sort(placements.begin(), placements.end(),
            [](const Placement& a, const Placement& b) { return a.sequence < b.sequence; });
  std::vector<exec::SceneBox> boxes;
  for (const Placement& p : placements) {
    exec::SceneBox box;
    box.size = {p.size[0] / 1000.0, p.size[1] / 1000.0, p.size[2] / 1000.0};
    box.pose = {(p.position.x + p.size[0] / 2.0) / 1000, (p.position.y + p.size[1] / 2.0) / 1000,
                p.position.z / 1000.0, 0};
    boxes.push_back(box);
  }
  return boxes;
}

}  // namespace jp
