// An immutable packing instance, made only by InstanceBuilder, which validates it.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/model/geometry.h"
#include "core/model/shape.h"
#include "core/model/status.h"

namespace jp {

enum class Rotation {
  kAny,      // all 6 axis permutations
  kUpright,  // z stays z: 2 orientations
  kNone,     // as given
};

inline constexpr int kMaxPickClass = 5;

// Which of an item's own axes may stand vertical (Bischoff & Ratcliff's orientation flags):
// bit a for axis a (x = 1, y = 2, z = 4), each with either yaw. It narrows `rotation`: the item
// may take the orientations `rotation` allows whose vertical extent is one of these axes.
using VerticalAxes = std::uint8_t;
inline constexpr VerticalAxes kAnyAxisVertical = 0b111;

struct ItemType {
  std::string sku;
  Dims size{};  // as given, in ticks
  std::int64_t quantity = 1;
  double weight = 0;  // kg per unit; 0: unknown (stability then assumes uniform density)
  Rotation rotation = Rotation::kAny;
  // kg that may rest on the unit's top, as the load path carries it (core/stability/).
  double max_load = std::numeric_limits<double>::infinity();
  // The thesis's picking-sequence class (Section 1-1-3), 1 (first, lowest) .. kMaxPickClass
  // (last, on top); 0: none. Classes two or more apart keep their order, in the placement
  // sequence and in what rests on what.
  int pick_class = 0;
  bool stackable = true;  // false: nothing may rest on its top
  // Irregular items (thesis 002, §3-1-4): the voxel model, its poses the only orientations
  // (`rotation` is then kNone and `size` the first pose's extent); null: a cuboid of `size`.
  // Last, so that aggregate initialisers keep their meaning.
  std::shared_ptr<const Shape> shape;
  VerticalAxes allowed_vertical = kAnyAxisVertical;  // non-empty; see VerticalAxes
};

// True if an item carries a shape: the order is then planned on voxels (docs/planners.md).
bool HasShapes(const std::vector<ItemType>& items);

// A pallet's centre-of-gravity window: the combined CoG's x, y inside [lo, hi] (ticks) and its
// height at most max_height_fraction of the load height (the highest top).
struct CogWindow {
  Length x_lo = 0, y_lo = 0, x_hi = 0, y_hi = 0;
  double max_height_fraction = 1.0;
};

// A pallet is loaded from above and may let units protrude over its edges (overhang); a bin
// (a tote, a carton, a container) keeps them inside.
enum class BinKind { kBin, kPallet };

struct BinType {
  Dims size{};
  double max_weight = std::numeric_limits<double>::infinity();  // kg
  // true: the side walls carry lateral contact forces (a tote, a carton); false: open sides, as
  // on a pallet. Only the floor ever carries weight.
  bool walls = false;
  std::optional<CogWindow> cog_window;
  // Last, so that aggregate initialisers {size, max_weight, ...} keep their meaning.
  BinKind kind = BinKind::kBin;
  // Pallets: how far a unit may protrude beyond the footprint on each side, along x and y
  // (ticks). Placements then range over [-overhang, size + overhang) on that axis (the origin
  // stays at the pallet's corner); only the deck [0, size) carries weight. Non-zero makes the
  // bin a pallet.
  std::array<Length, 2> overhang{0, 0};
  bool is_pallet() const { return kind == BinKind::kPallet || overhang[0] > 0 || overhang[1] > 0; }
};

// The floor that carries weight, as a box just under z = 0: a pallet's deck [0, size) in x and y
// (a part of a base beyond it rests on nothing); nullopt for a bin, whose floor is under every
// base (placements stay inside the bin).
inline std::optional<Box> DeckOf(const BinType& bin) {
  if (!bin.is_pallet()) return std::nullopt;
  return Box{{0, 0, -1}, {bin.size[0], bin.size[1], 0}};
}

// What a plan guarantees about staying put; each level includes the ones before it.
enum class StabilityLevel {
  kSupport,      // each base at least min_support supported
  kCom,          // and every unit's load resultant inside its contact hull, com_margin inside
  kEquilibrium,  // and the stack in static equilibrium with friction at every step (an LP)
};

struct StabilityOptions {
  StabilityLevel level = StabilityLevel::kSupport;
  Length com_margin = 0;   // ticks (the api converts from mm, rounding up)
  double friction = 0.5;   // Coulomb coefficient at every contact, kEquilibrium
  double lateral_g = 0.0;  // horizontal inertial load along +-x and +-y, in g, kEquilibrium
  // With lateral_g > 0: a reserve the plan keeps for a dynamic shake, in g (0: none). Every unit
  // resting on another carries its load only on that contact inset by lateral_margin x half the
  // unit's height on every side (the floor's contacts whole): the inset that gives a unit alone
  // on its contact lateral_margin g more before it tips. A restriction of the equilibrium LP:
  // what is guaranteed (and checked) is lateral_g (docs/stability.md, "Lateral margin").
  double lateral_margin = 0;
};

struct PackingOptions {
  double min_support = 0.75;  // fraction of the base that must rest on the floor or on tops
  bool sort_items = true;     // false: keep the given item order (the paper's Table II example)
  StabilityOptions stability;
  // Planning buffer (Jampacker paper §VI-A): a fraction of each unit's x and y extent as placed,
  // reserved around it so that a placement error does not push into a neighbour. 0: none.
  // Last, so that aggregate initialisers keep their meaning.
  double buffer = 0;
};

inline constexpr double kMaxBuffer = 0.5;  // options.buffer in [0, kMaxBuffer]

// The buffer's margin along an axis of extent d: ceil(buffer x d) ticks (with a relative
// tolerance of 1e-9, so that 0.1 x 30 is 3 and not 4 by rounding).
Length BufferMargin(double buffer, Length d);
// The reservation of a unit of real extents d: (dx + margin_x, dy + margin_y, dz); the real box
// sits at offset (floor(margin_x / 2), floor(margin_y / 2), 0) from the reservation's corner.
Dims ReservedSize(const Dims& d, double buffer);
Point ReservationOffset(const Dims& d, double buffer);
// The reservation a placed real box owns: reservations of a plan never overlap (the checker's
// kBufferOverlap); support and load are judged on real boxes.
Box ReservationOf(const Box& real, double buffer);

// Documented bounds of the stability options (api reports them to users).
inline constexpr double kMaxFriction = 2.0;       // (0, kMaxFriction]
inline constexpr double kMaxLateralG = 1.0;       // [0, kMaxLateralG]
inline constexpr double kMaxLateralMargin = 1.0;  // [0, kMaxLateralMargin]

// Documented limits; the api layer reports them to users.
inline constexpr std::int64_t kMaxUnits = 200'000;
inline constexpr std::int64_t kMaxItemTypes = kMaxUnits;  // a line per parcel is normal

class Instance {
 public:
  const BinType& bin() const { return bin_; }
  const std::vector<ItemType>& items() const { return items_; }
  const PackingOptions& options() const { return options_; }
  std::int64_t total_units() const { return total_units_; }
  // True if a rule beyond min_support applies (a level above kSupport, a pick class, a finite
  // max_load, an unstackable item): planners then place strictly top-down in sequence order
  // and check every step (core/stability/stability_model.h).
  bool strict_stability() const { return strict_stability_; }

 private:
  friend class InstanceBuilder;
  BinType bin_;
  std::vector<ItemType> items_;
  PackingOptions options_;
  std::int64_t total_units_ = 0;
  bool strict_stability_ = false;
};

// Which field of an instance Build() rejected, for callers that name fields their own way (the
// api layer turns it into a JSON pointer); the Status message names it in words.
struct InstanceField {
  enum class Part {
    kNone,
    kBinSize,  // axis
    kBinMaxWeight,
    kItems,          // the item list as a whole
    kItemSize,       // item, axis
    kItemQuantity,   // item
    kItemWeight,     // item
    kItemMaxLoad,    // item
    kItemPickClass,  // item
    kBinCogWindow,
    kBinOverhang,  // axis
    kOptionMinSupport,
    kOptionComMargin,
    kOptionFriction,
    kOptionLateralG,
    kOptionLateralMargin,
    kItemShape,  // item
    kOptionBuffer,
    kItemAllowedVertical,  // item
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
  // min_support in [0,1], max_load >= 0, pick_class in [0, kMaxPickClass], a cog_window inside
  // the bin's footprint with lo <= hi and a fraction in (0, 1], com_margin in [0, kMaxTicks],
  // friction in (0, kMaxFriction], lateral_g in [0, kMaxLateralG], lateral_margin in
  // [0, kMaxLateralMargin], buffer in [0, kMaxBuffer], shapes with poses, one voxel edge for all of
  // them, at most kMaxShapedItemTypes shaped lines); the error message names the offending field,
  // and `field` (if given) says which it is.
  Result<Instance> Build(InstanceField* field = nullptr) &&;

 private:
  Instance instance_;
};

// The distinct orientations an item may take, the given one first (when allowed): those
// `rotation` allows whose vertical extent is one of the `vertical` axes of `size`. Every planner
// enumerates orientations through it.
std::vector<Dims> AllowedOrientations(const Dims& size, Rotation rotation, VerticalAxes vertical);
inline std::vector<Dims> AllowedOrientations(const ItemType& item) {
  return AllowedOrientations(item.size, item.rotation, item.allowed_vertical);
}

}  // namespace jp
