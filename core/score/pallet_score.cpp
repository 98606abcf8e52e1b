#include "core/score/pallet_score.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace jp {

namespace {

// The scorer's minimum supported fraction of a base below which a box counts as an error
// (MINIMUM_OVERLAP of the competition's scorer; independent of the order's min_support).
constexpr double kMinSupportFraction = 0.4;

struct Extent {
  Box box;
  double area = 0;  // base area, ticks^2
  double mass = 0;  // kg, or volume when the pallet's units carry no weight
};

}  // namespace

double ScoreValueFunction::operator()(double raw) const {
  // The mesa [best - width/2, best + width/2] is worth 1; a one-sided function is also 1 on the
  // far side. The competition's valuate() ignores width on one-sided functions; Config1's are 0.
  const double left = best - width / 2, right = best + width / 2;
  const bool taper_left = side != Side::kPlus, taper_right = side != Side::kMinus;
  if (raw < left) {
    if (!taper_left) return 1;
    if (taper <= 0) return 0;
    return std::max(0.0, 1 - (left - raw) / taper);
  }
  if (raw > right) {
    if (!taper_right) return 1;
    if (taper <= 0) return 0;
    return std::max(0.0, 1 - (raw - right) / taper);
  }
  return 1;
}

PalletScore ScorePackList(const Instance& instance, const PackedBin& pallet, std::int64_t missing,
                          std::int64_t foreign, const ScoreConfig& config) {
  PalletScore s;
  const BinType& bin = instance.bin();
  const std::vector<Placement>& boxes = pallet.placements;
  const int n = static_cast<int>(boxes.size());
  s.boxes = n + foreign;
  s.missing = missing;
  auto error = [&](int box, const char* kind, std::string message) {
    s.error_list.push_back({box, kind, std::move(message)});
  };
  for (std::int64_t f = 0; f < foreign; ++f) {
    error(-1, "unordered", "an article the order does not have");
  }

  const Length length = bin.size[0], width = bin.size[1];
  std::vector<Extent> ext(n);
  double total_weight = 0;
  for (int i = 0; i < n; ++i) {
    const Placement& p = boxes[i];
    ext[i].box = BoxAt(p.position, p.size);
    ext[i].area = static_cast<double>(BaseArea(p.size));
    ext[i].mass = instance.items()[p.item].weight;
    total_weight += ext[i].mass;
  }
  s.weight = total_weight;
  // Units without weights (0 = unknown): the CoG of uniform density, as stability assumes.
  const bool by_volume = !(total_weight > 0);
  if (by_volume) {
    for (int i = 0; i < n; ++i) ext[i].mass = static_cast<double>(VolumeOf(ext[i].box));
  }

  // "Earlier" and "later" are by PackSequence (the placement's sequence), file order on ties.
  auto before = [&](int a, int b) {
    return boxes[a].sequence != boxes[b].sequence ? boxes[a].sequence < boxes[b].sequence : a < b;
  };

  std::vector<std::int64_t> copies(instance.items().size(), 0);
  std::int64_t connections = 0;
  double overlap_sum = 0;
  double box_volume = 0, moment_x = 0, moment_y = 0, moment_z = 0, mass = 0;
  Length top = 0;
  std::array<Length, 4> protrusion{};  // +x, -x, +y, -y: largest over all boxes, signed
  for (int i = 0; i < n; ++i) {
    const Placement& p = boxes[i];
    const Box& b = ext[i].box;
    const std::string at = "box " + std::to_string(i + 1);

    if (++copies[p.item] > instance.items()[p.item].quantity) {
      error(i, "unordered", at + ": more copies of its article than ordered");
    }
    const int previous = i == 0 ? -1 : boxes[i - 1].sequence;
    if (p.sequence != previous + 1) {
      error(i, "sequence",
            at + ": PackSequence " + std::to_string(p.sequence + 1) + " does not follow " +
                std::to_string(previous + 1));
    }

    // Overhang, per side, against the allowed overhang of that axis.
    const std::array<Length, 4> over{b.hi.x - length, -b.lo.x, b.hi.y - width, -b.lo.y};
    static const char* const kSide[4] = {"+x", "-x", "+y", "-y"};
    for (int side = 0; side < 4; ++side) {
      protrusion[side] = i == 0 ? over[side] : std::max(protrusion[side], over[side]);
      if (over[side] > bin.overhang[side / 2]) {
        error(i, "overhang",
              at + ": protrudes " + std::to_string(over[side]) + " ticks on " + kSide[side] +
                  ", more than allowed");
      }
    }

    // Support: on the deck if the base is at z = 0, else on the tops at its base's height.
    double supported = 0;
    bool on_later = false;
    if (b.lo.z == 0) {
      const Box deck{{0, 0, 0}, {length, width, 1}};
      supported = static_cast<double>(FootprintOverlap(b, deck));
      if (supported > 0) ++connections;
    } else {
      for (int j = 0; j < n; ++j) {
        if (j == i || ext[j].box.hi.z != b.lo.z) continue;
        const Area a = FootprintOverlap(b, ext[j].box);
        if (a <= 0) continue;
        supported += static_cast<double>(a);
        ++connections;
        on_later = on_later || before(i, j);
      }
    }
    const double fraction = ext[i].area > 0 ? supported / ext[i].area : 0;
    overlap_sum += fraction;
    if (fraction < kMinSupportFraction) {
      error(i, "support",
            at + ": " + std::to_string(fraction) + " of its base supported, less than 0.4");
    }
    if (on_later) error(i, "rests_on_later", at + ": rests on a box placed after it");

    bool intersects = b.lo.z < 0;
    for (int j = 0; j < n && !intersects; ++j) {
      intersects = j != i && before(j, i) && Overlaps(b, ext[j].box);
    }
    if (intersects) error(i, "intersects", at + ": intersects an earlier box or the pallet");

    top = std::max(top, b.hi.z);
    box_volume += static_cast<double>(VolumeOf(b));
    const double m = ext[i].mass;
    mass += m;
    moment_x += m * (static_cast<double>(b.lo.x + b.hi.x) / 2);
    moment_y += m * (static_cast<double>(b.lo.y + b.hi.y) / 2);
    moment_z += m * (static_cast<double>(b.lo.z + b.hi.z) / 2);
  }
  if (n > 0 && total_weight > bin.max_weight) {
    error(n - 1, "weight", "the pallet's load exceeds its max_weight");
  }
  if (n > 0 && top > bin.size[2]) {
    error(n - 1, "height", "the stack is higher than the pallet's max_height");
  }
  s.errors = static_cast<std::int64_t>(s.error_list.size());
  const double denominator = static_cast<double>(s.boxes + missing);
  s.right_stuff =
      denominator > 0 ? std::max(0.0, static_cast<double>(s.boxes - s.errors) / denominator) : 0;
  if (n == 0) return s;  // nothing on the pallet: every term 0, score 0

  s.height = static_cast<double>(top);
  s.overhang_raw = static_cast<double>(*std::max_element(protrusion.begin(), protrusion.end()));
  s.overhang = config.overhang(s.overhang_raw);
  const double base_x = static_cast<double>(length + std::max<Length>(0, protrusion[0]) +
                                            std::max<Length>(0, protrusion[1]));
  const double base_y = static_cast<double>(width + std::max<Length>(0, protrusion[2]) +
                                            std::max<Length>(0, protrusion[3]));
  const double storage = base_x * base_y * s.height;
  s.volume_density = storage > 0 ? std::min(1.0, box_volume / storage) : 0;
  s.overlap_fraction = overlap_sum / n;
  s.connections_below_raw = static_cast<double>(connections) / n;
  s.connections_below = config.connections_below(s.connections_below_raw);
  if (mass > 0) s.cog = {moment_x / mass, moment_y / mass, moment_z / mass};
  s.cog_inverse_relative_height =
      s.cog[2] > 0 ? std::min(1.0, s.volume_density * s.height / (2 * s.cog[2])) : 1;
  const double half_x = static_cast<double>(length) / 2, half_y = static_cast<double>(width) / 2;
  s.cog_offset = {(s.cog[0] - half_x) / half_x, (s.cog[1] - half_y) / half_y};
  s.cog_relative_offset_raw =
      std::max(0.0, 1 - std::max(std::abs(s.cog_offset[0]), std::abs(s.cog_offset[1])));
  s.cog_relative_offset = config.cog_offset(s.cog_relative_offset_raw);

  const double weights = config.w_overhang + config.w_volume_density + config.w_overlap_fraction +
                         config.w_connections_below + config.w_cog_height + config.w_cog_offset;
  const double additive =
      weights > 0 ? (config.w_overhang * s.overhang + config.w_volume_density * s.volume_density +
                     config.w_overlap_fraction * s.overlap_fraction +
                     config.w_connections_below * s.connections_below +
                     config.w_cog_height * s.cog_inverse_relative_height +
                     config.w_cog_offset * s.cog_relative_offset) /
                        weights
                  : 1;
  s.score = 100 * additive * (config.w_right_stuff > 0 ? s.right_stuff : 1);
  return s;
}

PalletScore ScorePallet(const Instance& instance, const PackedBin& pallet, std::int64_t missing,
                        const ScoreConfig& config) {
  return ScorePackList(instance, pallet, missing, 0, config);
}

}  // namespace jp
