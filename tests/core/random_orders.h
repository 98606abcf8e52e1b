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
  BinType bin_type;
  bin_type.size = bin;
  bin_type.max_weight = max_weight;
  builder.SetBin(bin_type).SetOptions(options);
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

// ---------------------------------------------------------------------------------------------
// Pallet orders for the stability rules (issue 8): the stability property test and
// bench/stability_bench.cpp. A 1200 x 800 mm pallet (height pallet_mm[2]), sizes in mm times
// ticks_per_mm; exactly `units` units drawn in [min_units, max_units].

enum class PalletMix {
  kMixedCartons,  // shipping cartons: 150-600 x 100-400 x 80-450 mm, 80-350 kg/m^3, mostly upright
  // MPV classes 1-5 item types relative to a reference bin (PalletOrderSpec::mpv_reference_mm,
  // half the pallet on each axis by default: about 8 MPV bins' worth per pallet), edges at least
  // 1/20 of the reference's.
  kMpvLike,
};

inline const char* PalletMixName(PalletMix m) {
  return m == PalletMix::kMixedCartons ? "cartons" : "mpv-like";
}

struct PalletOrderSpec {
  PalletMix mix = PalletMix::kMixedCartons;
  std::int64_t min_units = 5, max_units = 200;
  Dims pallet_mm{1200, 800, 1500};
  Dims mpv_reference_mm{600, 400, 750};  // kMpvLike: the bin the MPV fractions refer to
  Length ticks_per_mm = 1;
  bool walls = false;
  double max_weight = std::numeric_limits<double>::infinity();  // kg
  PackingOptions options;  // min_support and stability (com_margin in ticks) as given
  int max_item_types = 25;
  // Per item, the chance of each extra rule (0: never): a pick class 1..5, a finite max_load,
  // stackable false, weight 0 (the stability rules then assume uniform density).
  double pick_class_chance = 0;
  double max_load_chance = 0;
  double unstackable_chance = 0;
  double unweighed_chance = 0;
};

namespace detail {

inline double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
// Always draws, so that later draws do not depend on p.
inline bool Chance(std::mt19937_64& rng, double p) { return Uniform(rng, 0, 1) < p; }

// Splits `units` into `types` quantities >= 1 (types <= units).
inline std::vector<std::int64_t> SplitUnits(std::mt19937_64& rng, std::int64_t units, int types) {
  std::vector<std::int64_t> q(types, 1);
  for (std::int64_t u = types; u < units; ++u) ++q[rng() % types];
  return q;
}

inline std::string DimsText(const Dims& d) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

}  // namespace detail

inline RandomOrder MakePalletOrder(std::uint64_t seed, const PalletOrderSpec& spec) {
  std::mt19937_64 rng(seed);
  const Length t = spec.ticks_per_mm;
  const Dims pallet{spec.pallet_mm[0] * t, spec.pallet_mm[1] * t, spec.pallet_mm[2] * t};
  const std::int64_t units =
      spec.min_units + static_cast<std::int64_t>(rng() % (spec.max_units - spec.min_units + 1));
  const int types =
      1 + static_cast<int>(rng() % std::min<std::int64_t>(spec.max_item_types, units));
  const int mpv_class = 1 + static_cast<int>(rng() % 5);
  const std::vector<std::int64_t> quantities = detail::SplitUnits(rng, units, types);

  BinType bin;
  bin.size = pallet;
  bin.walls = spec.walls;
  bin.max_weight = spec.max_weight;
  InstanceBuilder builder;
  builder.SetBin(bin).SetOptions(spec.options);
  const StabilityOptions& st = spec.options.stability;
  const char* levels[] = {"support", "com", "equilibrium"};
  std::string desc =
      "seed " + std::to_string(seed) + ": " + PalletMixName(spec.mix) +
      (spec.mix == PalletMix::kMpvLike ? std::to_string(mpv_class) : "") + " pallet " +
      detail::DimsText(pallet) + (spec.walls ? " walls" : "") + " ticks/mm " + std::to_string(t) +
      " min_support " + std::to_string(spec.options.min_support).substr(0, 4) + " level " +
      levels[static_cast<int>(st.level)] + " com_margin " + std::to_string(st.com_margin) +
      " friction " + std::to_string(st.friction).substr(0, 4) + " lateral_g " +
      std::to_string(st.lateral_g).substr(0, 4) +
      (st.lateral_margin > 0 ? " lateral_margin " + std::to_string(st.lateral_margin).substr(0, 4)
                             : "") +
      (std::isfinite(spec.max_weight) ? " max_weight " + std::to_string(spec.max_weight) : "") +
      "; " + std::to_string(units) + " units:";
  for (int k = 0; k < types; ++k) {
    ItemType item;
    item.sku = "S";
    item.sku += std::to_string(k);  // (not "S" + ...: GCC 12's -Wrestrict false positive)
    item.quantity = quantities[k];
    if (spec.mix == PalletMix::kMixedCartons) {
      item.size = {detail::Draw(rng, 150, 600) * t, detail::Draw(rng, 100, 400) * t,
                   detail::Draw(rng, 80, 450) * t};
      const int r = static_cast<int>(rng() % 10);
      item.rotation = r < 7 ? Rotation::kUpright : r < 9 ? Rotation::kAny : Rotation::kNone;
    } else {
      const Dims ref{spec.mpv_reference_mm[0] * t, spec.mpv_reference_mm[1] * t,
                     spec.mpv_reference_mm[2] * t};
      item.size = detail::MpvItem(rng, mpv_class, ref);
      for (int a = 0; a < 3; ++a) item.size[a] = std::max(item.size[a], ref[a] / 20);
      item.rotation = rng() % 2 == 0 ? Rotation::kAny : Rotation::kUpright;
    }
    const double m3 = static_cast<double>(item.size[0]) * item.size[1] * item.size[2] /
                      (1e9 * static_cast<double>(t * t * t));
    item.weight = m3 * detail::Uniform(rng, spec.mix == PalletMix::kMixedCartons ? 80 : 100,
                                       spec.mix == PalletMix::kMixedCartons ? 350 : 400);
    // Draw every extra whether or not it applies, so that the same seed gives the same sizes
    // whatever the chances.
    const int pick_class = 1 + static_cast<int>(rng() % kMaxPickClass);
    const bool has_pick_class = detail::Chance(rng, spec.pick_class_chance);
    const double load_factor = rng() % 20 == 0 ? 0.0 : detail::Uniform(rng, 0.5, 8);
    const bool has_max_load = detail::Chance(rng, spec.max_load_chance);
    const bool unstackable = detail::Chance(rng, spec.unstackable_chance);
    const bool unweighed = detail::Chance(rng, spec.unweighed_chance);
    if (has_pick_class) item.pick_class = pick_class;
    // Relative to the unit's own weight (a carton bears a few times its own weight).
    if (has_max_load) item.max_load = load_factor * std::max(item.weight, 1.0);
    item.stackable = !unstackable;
    if (unweighed) item.weight = 0;
    desc +=
        " " + item.sku + "=" + detail::DimsText(item.size) + "*" + std::to_string(item.quantity) +
        "/" +
        (item.rotation == Rotation::kAny       ? "A"
         : item.rotation == Rotation::kUpright ? "U"
                                               : "N") +
        "/w" + std::to_string(item.weight).substr(0, 6) +
        (item.pick_class != 0 ? "/c" + std::to_string(item.pick_class) : "") +
        (std::isfinite(item.max_load) ? "/L" + std::to_string(item.max_load).substr(0, 6) : "") +
        (item.stackable ? "" : "/unstackable");
    builder.AddItem(std::move(item));
  }
  Result<Instance> instance = std::move(builder).Build();
  if (!instance.ok())
    return {Instance{}, desc + " INVALID: " + instance.status().ToString(), false};
  return {std::move(instance).value(), desc};
}

// The property test's draw: everything but the level from the seed (the same seed gives the same
// items at every level), with the extra rules switched on at random.
struct StabilityLevelSpec {
  StabilityLevel level = StabilityLevel::kSupport;
  double lateral_g = 0;  // kEquilibrium
};

inline PalletOrderSpec RandomPalletSpec(std::uint64_t seed, const StabilityLevelSpec& level,
                                        std::int64_t min_units, std::int64_t max_units) {
  std::mt19937_64 rng(seed ^ 0x5eed5eed5eedULL);
  PalletOrderSpec spec;
  spec.mix = rng() % 2 == 0 ? PalletMix::kMixedCartons : PalletMix::kMpvLike;
  spec.min_units = min_units;
  spec.max_units = max_units;
  spec.pallet_mm[2] = rng() % 2 == 0 ? 1500 : detail::Draw(rng, 600, 2200);
  spec.ticks_per_mm = rng() % 4 == 0 ? 8 : 1;
  spec.walls = rng() % 4 == 0;
  if (rng() % 4 == 0) spec.max_weight = detail::Uniform(rng, 300, 1500);
  const double supports[] = {0.5, 0.75, 1.0};
  spec.options.min_support = supports[rng() % 3];
  spec.options.sort_items = rng() % 8 != 0;
  const Length com_margin = rng() % 2 == 0 ? 0 : detail::Draw(rng, 1, 30) * spec.ticks_per_mm;
  const double friction = rng() % 3 == 0 ? detail::Uniform(rng, 0.3, 0.9) : 0.5;
  spec.options.stability.level = level.level;
  if (level.level != StabilityLevel::kSupport) spec.options.stability.com_margin = com_margin;
  if (level.level == StabilityLevel::kEquilibrium) {
    spec.options.stability.friction = friction;
    spec.options.stability.lateral_g = level.lateral_g;
  }
  // Each extra rule in about half the orders, then for a share of the items.
  auto share = [&](double p) { return rng() % 2 == 0 ? p : 0.0; };
  spec.pick_class_chance = share(0.8);
  spec.max_load_chance = share(0.4);
  spec.unstackable_chance = share(0.15);
  spec.unweighed_chance = share(0.2);
  // A quarter of the lateral-load orders keep a lateral_margin (0.1, 0.2 or 0.3 g), from the seed
  // alone so that the draws above stay those of earlier releases.
  if (level.level == StabilityLevel::kEquilibrium && level.lateral_g > 0 && seed % 4 == 0) {
    spec.options.stability.lateral_margin = 0.1 * static_cast<double>(1 + seed / 4 % 3);
  }
  return spec;
}

}  // namespace jp::random_orders
