// An immutable packing instance, made only by InstanceBuilder, which validates it.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/model/geometry.h"
#include "core/model/status.h"

namespace jp {

enum class Rotation {
  kAny,      // all 6 axis permutations
  kUpright,  // z stays z: 2 orientations
  kNone,     // as given
};

struct ItemType {
  std::string sku;
  Dims size{};  // as given, in ticks
  std::int64_t quantity = 1;
  double weight = 0;  // per unit
  Rotation rotation = Rotation::kAny;
};

struct BinType {
  Dims size{};
  double max_weight = std::numeric_limits<double>::infinity();
};

struct PackingOptions {
  double min_support = 0.75;  // fraction of the base that must rest on the floor or on tops
  bool sort_items = true;     // false: keep the given item order (the paper's Table II example)
};

// Documented limits; the api layer reports them to users.
inline constexpr std::int64_t kMaxUnits = 200'000;
inline constexpr std::int64_t kMaxItemTypes = kMaxUnits;  // a line per parcel is normal

class Instance {
 public:
  const BinType& bin() const { return bin_; }
  const std::vector<ItemType>& items() const { return items_; }
  const PackingOptions& options() const { return options_; }
  std::int64_t total_units() const { return total_units_; }

 private:
  friend class InstanceBuilder;
  BinType bin_;
  std::vector<ItemType> items_;
  PackingOptions options_;
  std::int64_t total_units_ = 0;
};

// Which field of an instance Build() rejected, for callers that name fields their own way (the
// api layer turns it into a JSON pointer); the Status message names it in words.
struct InstanceField {
  enum class Part {
    kNone,
    kBinSize,  // axis
    kBinMaxWeight,
    kItems,         // the item list as a whole
    kItemSize,      // item, axis
    kItemQuantity,  // item
    kItemWeight,    // item
    kOptionMinSupport,
  };
  Part part = Part::kNone;
  int item = -1;        // index into the items, for kItem*
  int axis = -1;        // 0..2, for sizes
  std::string problem;  // the message without the field, e.g. "must be >= 0"
};

class InstanceBuilder {
 public:
  InstanceBuilder& SetBin(BinType bin);
  InstanceBuilder& AddItem(ItemType item);
  InstanceBuilder& SetOptions(PackingOptions options);
  // Checks every invariant (positive sizes within kMaxTicks, quantities, limits, finite weights,
  // min_support in [0,1]); the error message names the offending field, and `field` (if given)
  // says which it is.
  Result<Instance> Build(InstanceField* field = nullptr) &&;

 private:
  Instance instance_;
};

// The distinct orientations an item may take, the given one first.
std::vector<Dims> AllowedOrientations(const Dims& size, Rotation rotation);

}  // namespace jp
