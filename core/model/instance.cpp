#include "core/model/instance.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace jp {

InstanceBuilder& InstanceBuilder::SetBin(BinType bin) {
  instance_.bin_ = bin;
  return *this;
}
InstanceBuilder& InstanceBuilder::AddItem(ItemType item) {
  instance_.items_.push_back(std::move(item));
  return *this;
}
InstanceBuilder& InstanceBuilder::SetOptions(PackingOptions options) {
  instance_.options_ = options;
  return *this;
}

namespace {

using Part = InstanceField::Part;

std::string Describe(const InstanceField& f) {
  const std::string item = "item " + std::to_string(f.item);
  const std::string axis = " axis " + std::to_string(f.axis);
  switch (f.part) {
    case Part::kNone: return "instance";
    case Part::kBinSize: return "bin size" + axis;
    case Part::kBinMaxWeight: return "bin max_weight";
    case Part::kItems: return "items";
    case Part::kItemSize: return item + " size" + axis;
    case Part::kItemQuantity: return item + " quantity";
    case Part::kItemWeight: return item + " weight";
    case Part::kItemMaxLoad: return item + " max_load";
    case Part::kItemPickClass: return item + " pick_class";
    case Part::kBinCogWindow: return "bin cog_window";
    case Part::kBinOverhang: return "bin overhang" + axis;
    case Part::kOptionMinSupport: return "option min_support";
    case Part::kOptionComMargin: return "option com_margin";
    case Part::kOptionFriction: return "option friction";
    case Part::kOptionLateralG: return "option lateral_g";
    case Part::kOptionLateralMargin: return "option lateral_margin";
    case Part::kItemShape: return item + " shape";
    case Part::kOptionBuffer: return "option buffer";
    case Part::kItemAllowedVertical: return item + " allowed_vertical";
  }
  return "instance";
}

// The first problem found: the field, a message naming it in words.
class Rejection {
 public:
  explicit Rejection(InstanceField* out) : out_(out) {}
  Status operator()(Part part, std::string problem, int item = -1, int axis = -1) {
    InstanceField f{part, item, axis, std::move(problem)};
    Status s = Status::InvalidArgument(Describe(f) + ": " + f.problem);
    if (out_) *out_ = std::move(f);
    return s;
  }

 private:
  InstanceField* out_;
};

std::optional<int> BadAxis(const Dims& d) {
  for (int a = 0; a < 3; ++a) {
    if (d[a] <= 0 || d[a] > kMaxTicks) return a;
  }
  return std::nullopt;
}

std::string TicksRange() { return "must be in (0, " + std::to_string(kMaxTicks) + "] ticks"; }

}  // namespace

Result<Instance> InstanceBuilder::Build(InstanceField* field) && {
  Instance& in = instance_;
  Rejection reject(field);
  if (auto a = BadAxis(in.bin_.size)) return reject(Part::kBinSize, TicksRange(), -1, *a);
  if (std::isnan(in.bin_.max_weight) || in.bin_.max_weight < 0) {
    return reject(Part::kBinMaxWeight, "must be >= 0");
  }
  if (in.items_.empty()) return reject(Part::kItems, "must not be empty");
  if (static_cast<std::int64_t>(in.items_.size()) > kMaxItemTypes) {
    return reject(Part::kItems, "at most " + std::to_string(kMaxItemTypes) + " entries");
  }
  if (!(in.options_.min_support >= 0 && in.options_.min_support <= 1)) {
    return reject(Part::kOptionMinSupport, "must be in [0, 1]");
  }
  const StabilityOptions& st = in.options_.stability;
  if (st.com_margin < 0 || st.com_margin > kMaxTicks) {
    return reject(Part::kOptionComMargin,
                  "must be in [0, " + std::to_string(kMaxTicks) + "] ticks");
  }
  if (!(st.friction > 0 && st.friction <= kMaxFriction)) {
    return reject(Part::kOptionFriction, "must be in (0, 2]");
  }
  if (!(st.lateral_g >= 0 && st.lateral_g <= kMaxLateralG)) {
    return reject(Part::kOptionLateralG, "must be in [0, 1]");
  }
  if (!(st.lateral_margin >= 0 && st.lateral_margin <= kMaxLateralMargin)) {
    return reject(Part::kOptionLateralMargin, "must be in [0, 1]");
  }
  if (!(in.options_.buffer >= 0 && in.options_.buffer <= kMaxBuffer)) {
    return reject(Part::kOptionBuffer, "must be in [0, 0.5]");
  }
  for (int a = 0; a < 2; ++a) {
    const Length o = in.bin_.overhang[a];
    if (o < 0 || o > in.bin_.size[a]) {
      return reject(Part::kBinOverhang, "must be in [0, the bin's size on that axis] ticks", -1, a);
    }
  }
  if (const std::optional<CogWindow>& w = in.bin_.cog_window) {
    if (w->x_lo < 0 || w->y_lo < 0 || w->x_lo > w->x_hi || w->y_lo > w->y_hi ||
        w->x_hi > in.bin_.size[0] || w->y_hi > in.bin_.size[1]) {
      return reject(Part::kBinCogWindow, "x and y must be ranges [lo, hi] inside the bin");
    }
    if (!(w->max_height_fraction > 0 && w->max_height_fraction <= 1)) {
      return reject(Part::kBinCogWindow, "max_height_fraction must be in (0, 1]");
    }
  }
  bool strict = st.level != StabilityLevel::kSupport;
  std::int64_t units = 0;
  Length voxel = 0;
  int shaped = 0;
  for (std::size_t i = 0; i < in.items_.size(); ++i) {
    const ItemType& it = in.items_[i];
    const int item = static_cast<int>(i);
    if (auto a = BadAxis(it.size)) return reject(Part::kItemSize, TicksRange(), item, *a);
    if (it.quantity < 1 || it.quantity > kMaxUnits) {
      return reject(Part::kItemQuantity, "must be in [1, " + std::to_string(kMaxUnits) + "]", item);
    }
    if (!std::isfinite(it.weight) || it.weight < 0) {
      return reject(Part::kItemWeight, "must be a finite number >= 0", item);
    }
    if (std::isnan(it.max_load) || it.max_load < 0) {
      return reject(Part::kItemMaxLoad, "must be a number >= 0", item);
    }
    if (it.pick_class < 0 || it.pick_class > kMaxPickClass) {
      return reject(Part::kItemPickClass, "must be in [1, 5]", item);
    }
    if (it.allowed_vertical == 0 || (it.allowed_vertical & ~kAnyAxisVertical) != 0) {
      return reject(Part::kItemAllowedVertical, "must name at least one of the axes x, y, z", item);
    }
    if (it.shape && it.allowed_vertical != kAnyAxisVertical) {
      return reject(Part::kItemAllowedVertical, "is not offered for items with a shape", item);
    }
    if (AllowedOrientations(it).empty()) {
      return reject(Part::kItemAllowedVertical, "leaves no orientation its rotation allows", item);
    }
    if (it.shape) {
      if (it.shape->poses.empty() || it.shape->voxel < 1) {
        return reject(Part::kItemShape, "must have a pose and a voxel edge >= 1 tick", item);
      }
      if (voxel != 0 && it.shape->voxel != voxel) {
        return reject(Part::kItemShape, "every shape of an order needs the same voxel edge", item);
      }
      voxel = it.shape->voxel;
      if (++shaped > kMaxShapedItemTypes) {
        return reject(Part::kItemShape,
                      "at most " + std::to_string(kMaxShapedItemTypes) + " items with a shape",
                      item);
      }
    }
    strict = strict || it.pick_class != 0 || !it.stackable || std::isfinite(it.max_load);
    units += it.quantity;
    if (units > kMaxUnits) {
      return reject(Part::kItems, "at most " + std::to_string(kMaxUnits) + " units in all");
    }
  }
  in.total_units_ = units;
  in.strict_stability_ = strict;
  return std::move(in);
}

bool HasShapes(const std::vector<ItemType>& items) {
  return std::any_of(items.begin(), items.end(),
                     [](const ItemType& i) { return i.shape != nullptr; });
}

std::vector<Dims> AllowedOrientations(const Dims& s, Rotation rotation, VerticalAxes vertical) {
  // Permutations of the given axes onto x, y, z: identity and its yaw, then the rest.
  static constexpr int kPermutations[6][3] = {{0, 1, 2}, {1, 0, 2}, {0, 2, 1},
                                              {2, 0, 1}, {1, 2, 0}, {2, 1, 0}};
  const int allowed = rotation == Rotation::kNone ? 1 : rotation == Rotation::kUpright ? 2 : 6;
  std::vector<Dims> out;
  for (int k = 0; k < allowed; ++k) {
    const int* perm = kPermutations[k];
    if ((vertical & (1u << perm[2])) == 0) continue;
    const Dims d{s[perm[0]], s[perm[1]], s[perm[2]]};
    if (std::find(out.begin(), out.end(), d) == out.end()) out.push_back(d);
  }
  return out;
}

Length BufferMargin(double buffer, Length d) {
  if (buffer <= 0) return 0;
  const double exact = buffer * static_cast<double>(d);
  return static_cast<Length>(std::ceil(exact - 1e-9 * exact));
}

Dims ReservedSize(const Dims& d, double buffer) {
  return {d[0] + BufferMargin(buffer, d[0]), d[1] + BufferMargin(buffer, d[1]), d[2]};
}

Point ReservationOffset(const Dims& d, double buffer) {
  return {BufferMargin(buffer, d[0]) / 2, BufferMargin(buffer, d[1]) / 2, 0};
}

Box ReservationOf(const Box& real, double buffer) {
  const Dims d{real.hi.x - real.lo.x, real.hi.y - real.lo.y, real.hi.z - real.lo.z};
  const Point off = ReservationOffset(d, buffer);
  const Point lo{real.lo.x - off.x, real.lo.y - off.y, real.lo.z};
  return BoxAt(lo, ReservedSize(d, buffer));
}

}  // namespace jp
