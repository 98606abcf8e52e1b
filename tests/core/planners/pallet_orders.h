// Seeded random pallet orders for the stability tests: cartons on a 1200 x 800 pallet (ticks =
// mm, load height 1500), weighed 1..25 kg, with pick classes, max_load and unstackable items
// when asked. One seed fully determines one order.
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "core/model/instance.h"

namespace jp::pallet_orders {

struct PalletSpec {
  std::int64_t units = 30;
  StabilityLevel level = StabilityLevel::kSupport;
  Length com_margin = 0;
  double lateral_g = 0;
  bool rules = false;  // pick classes, a few finite max_loads and unstackable items
  int item_types = 8;
};

inline Instance MakePalletOrder(std::uint64_t seed, const PalletSpec& spec) {
  std::mt19937_64 rng(seed);
  auto draw = [&](Length lo, Length hi) {
    return std::uniform_int_distribution<Length>(lo, hi)(rng);
  };
  InstanceBuilder b;
  b.SetBin({{1200, 800, 1500}});
  std::int64_t left = spec.units;
  for (int i = 0; i < spec.item_types && left > 0; ++i) {
    ItemType item;
    item.sku = "c" + std::to_string(i);
    item.size = {draw(150, 600), draw(150, 400), draw(100, 400)};
    item.quantity = i + 1 == spec.item_types
                        ? left
                        : std::min<std::int64_t>(left, draw(1, 2 * spec.units / spec.item_types));
    left -= item.quantity;
    item.weight = static_cast<double>(draw(10, 250)) / 10;
    item.rotation = Rotation::kUpright;
    if (spec.rules) {
      item.pick_class = static_cast<int>(draw(0, 3));
      if (draw(0, 4) == 0) item.max_load = item.weight * static_cast<double>(draw(1, 4));
      if (draw(0, 9) == 0) item.stackable = false;
    }
    b.AddItem(item);
  }
  PackingOptions options;
  options.stability = {
      .level = spec.level, .com_margin = spec.com_margin, .lateral_g = spec.lateral_g};
  b.SetOptions(options);
  return std::move(b).Build().value();
}

}  // namespace jp::pallet_orders
