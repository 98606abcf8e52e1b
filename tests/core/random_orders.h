// Seeded random packing orders for property tests: one seed fully determines one order, so a
// failure is reproduced from its seed alone. Header-only so any test binary can include it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/model/instance.h"

namespace jp::random_orders {

enum class SizeMix { kUniformSmall, kUniformLarge, kMpvClass, kFlat, kSticks, kFractional };

inline const char* SizeMixName(SizeMix m) {
  switch (m) {
    case SizeMix::kUniformSmall: return "uniform-small";
    case SizeMix::kUniformLarge: return "uniform-large";
    case SizeMix::kMpvClass: return "mpv-class";
    case SizeMix::kFlat: return "flat";
    case SizeMix::kSticks: return "sticks";
    case SizeMix::kFractional: return "fractional";
  }
  return "?";
}

struct RandomOrderSpec {
  std::int64_t max_units = 60;  // quantities are clipped so the order holds at most this many
  int min_item_types = 1;
  int max_item_types = 8;
};

struct RandomOrder {
  Instance instance;
  std::string description;  // what was drawn, for failure messages
  bool valid = true;        // false only on a generator bug (the builder refused the order)
};

namespace detail {

inline Length Draw(std::mt19937_64& rng, Length lo, Length hi) {
  lo = std::max<Length>(1, lo);
  hi = std::max(lo, hi);
  return std::uniform_int_distribution<Length>(lo, hi)(rng);
}

// Martello-Pisinger-Vigo item types 1-5 relative to bin (W, H, D); classes 1-5 draw their own
// type with probability 0.6 and each other type with 0.1.
inline Dims MpvItem(std::mt19937_64& rng, int mpv_class, const Dims& b) {
  int type = mpv_class;
  if (std::uniform_real_distribution<double>(0, 1)(rng) >= 0.6) {
    do type = 1 + static_cast<int>(rng() % 5);
    while (type == mpv_class);
  }
  auto part = [&](Length side, int num_lo, int den_lo, int num_hi, int den_hi) {
    return Draw(rng, side * num_lo / den_lo, side * num_hi / den_hi);
  };
  switch (type) {
    case 1: return {part(b[0], 0, 1, 1, 2), part(b[1], 2, 3, 1, 1), part(b[2], 2, 3, 1, 1)};
    case 2: return {part(b[0], 2, 3, 1, 1), part(b[1], 0, 1, 1, 2), part(b[2], 2, 3, 1, 1)};
    case 3: return {part(b[0], 2, 3, 1, 1), part(b[1], 2, 3, 1, 1), part(b[2], 0, 1, 1, 2)};
    case 4: return {part(b[0], 1, 2, 1, 1), part(b[1], 1, 2, 1, 1), part(b[2], 1, 2, 1, 1)};
    default: return {part(b[0], 0, 1, 1, 2), part(b[1], 0, 1, 1, 2), part(b[2], 0, 1, 1, 2)};
  }
}

inline Dims ItemSize(std::mt19937_64& rng, SizeMix mix, int mpv_class, const Dims& b) {
  switch (mix) {
    case SizeMix::kUniformSmall:
      return {Draw(rng, 1, b[0] / 4), Draw(rng, 1, b[1] / 4), Draw(rng, 1, b[2] / 4)};
    case SizeMix::kUniformLarge:
      return {Draw(rng, b[0] / 2, b[0]), Draw(rng, b[1] / 2, b[1]), Draw(rng, b[2] / 2, b[2])};
    case SizeMix::kMpvClass: return MpvItem(rng, mpv_class, b);
    case SizeMix::kFlat:
      return {Draw(rng, b[0] / 8, b[0] / 2), Draw(rng, b[1] / 8, b[1] / 2),
              Draw(rng, 1, b[2] / 10)};
    case SizeMix::kSticks: {
      Dims d{Draw(rng, 1, b[0] / 10), Draw(rng, 1, b[1] / 10), Draw(rng, 1, b[2] / 10)};
      const int axis = static_cast<int>(rng() % 3);
      d[axis] = Draw(rng, b[axis] / 2, b[axis]);
      return d;
    }
    case SizeMix::kFractional:
      // Fine ticks: sizes share no common grid, so faces rarely line up by accident.
      return {Draw(rng, b[0] / 20, b[0] / 3), Draw(rng, b[1] / 20, b[1] / 3),
              Draw(rng, b[2] / 20, b[2] / 3)};
  }
  return {1, 1, 1};
}

inline Dims BinSize(std::mt19937_64& rng, SizeMix mix) {
  if (mix == SizeMix::kFractional) {
    // As if a 1.2 x 0.8 x 1.0 m pallet were given in mm with sizes to 1/8 mm.
    const Length scale = std::uniform_int_distribution<int>(0, 1)(rng) ? 8 : 1000;
    return {1200 * scale + Draw(rng, 0, 7), 800 * scale + Draw(rng, 0, 7),
            1000 * scale + Draw(rng, 0, 7)};
  }
  switch (rng() % 5) {
    case 0: return {10, 10, 10};
    case 1: return {40, 40, 40};
    case 2: return {100, 100, 100};
    case 3: return {120, 80, 100};
    default: return {Draw(rng, 8, 60), Draw(rng, 8, 60), Draw(rng, 8, 120)};
  }
}

}  // namespace detail

inline RandomOrder MakeRandomOrder(std::uint64_t seed, const RandomOrderSpec& spec = {}) {
  std::mt19937_64 rng(seed);
  const SizeMix mix = static_cast<SizeMix>(rng() % 6);
  const int mpv_class = 1 + static_cast<int>(rng() % 5);
  const Dims bin = detail::BinSize(rng, mix);
  const double supports[] = {0.0, 0.5, 0.75, 1.0};
  PackingOptions options;
  options.min_support = supports[rng() % 4];
  options.sort_items = rng() % 4 != 0;
  // Rotation: one rule for the whole order, or mixed per item.
  const int rotation_rule = static_cast<int>(rng() % 4);  // 3 = mixed
  const bool weighted = rng() % 2 == 0;
  const bool capped = weighted && rng() % 3 != 0;
  const double max_weight = capped ? std::uniform_real_distribution<double>(5, 60)(rng)
                                   : std::numeric_limits<double>::infinity();
  const int types = spec.min_item_types +
                    static_cast<int>(rng() % (spec.max_item_types - spec.min_item_types + 1));

  InstanceBuilder builder;
  builder.SetBin({bin, max_weight}).SetOptions(options);
  std::int64_t units = 0;
  std::string desc = "seed " + std::to_string(seed) + ": " + SizeMixName(mix) +
                     (mix == SizeMix::kMpvClass ? std::to_string(mpv_class) : "") + " bin " +
                     std::to_string(bin[0]) + "x" + std::to_string(bin[1]) + "x" +
                     std::to_string(bin[2]) + " min_support " +
                     std::to_string(options.min_support).substr(0, 4) +
                     (options.sort_items ? "" : " unsorted") +
                     (capped ? " max_weight " + std::to_string(max_weight) : "") + "; items:";
  for (int t = 0; t < types && units < spec.max_units; ++t) {
    ItemType item;
    item.sku = "S" + std::to_string(t);
    item.size = detail::ItemSize(rng, mix, mpv_class, bin);
    // Now and then an item that fits no bin, to exercise the unpacked list.
    if (rng() % 40 == 0) item.size[rng() % 3] = bin[0] + bin[1] + bin[2];
    const int rule = rotation_rule == 3 ? static_cast<int>(rng() % 3) : rotation_rule;
    item.rotation = rule == 0 ? Rotation::kAny : rule == 1 ? Rotation::kUpright : Rotation::kNone;
    item.quantity =
        std::min<std::int64_t>(1 + static_cast<std::int64_t>(rng() % 20), spec.max_units - units);
    item.weight = weighted ? std::uniform_real_distribution<double>(0, 12)(rng) : 0;
    if (capped && rng() % 30 == 0) item.weight = max_weight * 1.5;  // too heavy for any bin
    units += item.quantity;
    desc += " " + item.sku + "=" + std::to_string(item.size[0]) + "x" +
            std::to_string(item.size[1]) + "x" + std::to_string(item.size[2]) + "*" +
            std::to_string(item.quantity) + "/" + "AUN"[rule] +
            (weighted ? "/w" + std::to_string(item.weight) : "");
    builder.AddItem(std::move(item));
  }
  Result<Instance> instance = std::move(builder).Build();
  // The generator only makes valid orders; a failure here is a generator bug, made loud.
  if (!instance.ok())
    return {Instance{}, desc + " INVALID: " + instance.status().ToString(), false};
  return {std::move(instance).value(), desc};
}

}  // namespace jp::random_orders
