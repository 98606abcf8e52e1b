#include "core/model/instance.h"

#include <algorithm>
#include <cmath>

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
Status CheckDims(const Dims& d, const std::string& field) {
  for (int a = 0; a < 3; ++a) {
    if (d[a] <= 0 || d[a] > kMaxTicks) {
      return Status::InvalidArgument(field + "/" + std::to_string(a) + ": must be in (0, " +
                                     std::to_string(kMaxTicks) + "] ticks");
    }
  }
  return Status::Ok();
}
}  // namespace

Result<Instance> InstanceBuilder::Build() && {
  Instance& in = instance_;
  if (Status s = CheckDims(in.bin_.size, "/bin/size"); !s.ok()) return s;
  if (std::isnan(in.bin_.max_weight) || in.bin_.max_weight < 0) {
    return Status::InvalidArgument("/bin/max_weight: must be >= 0");
  }
  if (in.items_.empty()) return Status::InvalidArgument("/items: must not be empty");
  if (static_cast<std::int64_t>(in.items_.size()) > kMaxItemTypes) {
    return Status::InvalidArgument("/items: at most " + std::to_string(kMaxItemTypes) + " entries");
  }
  if (!(in.options_.min_support >= 0 && in.options_.min_support <= 1)) {
    return Status::InvalidArgument("/options/min_support: must be in [0, 1]");
  }
  std::int64_t units = 0;
  for (std::size_t i = 0; i < in.items_.size(); ++i) {
    const ItemType& it = in.items_[i];
    const std::string field = "/items/" + std::to_string(i);
    if (Status s = CheckDims(it.size, field + "/size"); !s.ok()) return s;
    if (it.quantity < 1 || it.quantity > kMaxUnits) {
      return Status::InvalidArgument(field + "/quantity: must be in [1, " + std::to_string(kMaxUnits) + "]");
    }
    if (!std::isfinite(it.weight) || it.weight < 0) {
      return Status::InvalidArgument(field + "/weight: must be a finite number >= 0");
    }
    units += it.quantity;
    if (units > kMaxUnits) {
      return Status::InvalidArgument("/items: at most " + std::to_string(kMaxUnits) + " units in all");
    }
  }
  in.total_units_ = units;
  return std::move(in);
}

std::vector<Dims> AllowedOrientations(const Dims& s, Rotation rotation) {
  std::vector<Dims> out;
  auto add = [&](Dims d) {
    if (std::find(out.begin(), out.end(), d) == out.end()) out.push_back(d);
  };
  add(s);
  if (rotation == Rotation::kNone) return out;
  add({s[1], s[0], s[2]});
  if (rotation == Rotation::kUpright) return out;
  add({s[0], s[2], s[1]});
  add({s[2], s[0], s[1]});
  add({s[1], s[2], s[0]});
  add({s[2], s[1], s[0]});
  return out;
}

}  // namespace jp
