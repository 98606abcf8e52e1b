// The motion planner's collision model (FCL, headers only in collision_world.cpp): the arm as
// capsules along LinkFrames, the suction tool as a cylinder, the carried box hanging under the
// tool face, and the cell's obstacles: the floor, the bin's floor and walls (Cell::bin_walls)
// or the pallet deck, the boxes already placed, the conveyor and the box waiting on it.
//
// Nominal arm radii (m), sized for KUKA KR 120/150-class arms from their data-sheet drawings
// (covering, not tight): base column 0.35 (floor to c1, joint 1's axis), shoulder 0.25 (the
// column's top to joint 2), upper arm 0.20 (joint 2 to joint 3), elbow 0.18 (joint 3 to the
// forearm's start), forearm 0.13 (to the wrist centre), wrist 0.10 (wrist centre to the flange,
// ending at the flange), tool 0.06 (cylinder, flange to the cup face). The planner pads the
// arm, tool and carried box by `padding` in free-space moves (swept samples are discrete; the
// padding covers what moves between them) and not in the vertical Cartesian moves near contact.
//
// Exact contact is not a collision: every obstacle box (placed boxes, deck, floor, walls,
// conveyor) is shrunk by kContactClearance on every face, so a box put down on another, or
// against a neighbour, or a cup on a box top, leaves 1 mm. At the place stage the carried box
// is also not tested against what lies below its base (the surface it is put down on).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "executor/cell/cell.h"
#include "executor/motion/motion_planner.h"

namespace jp::exec {

inline constexpr double kContactClearance = 0.001;  // m, per face of every obstacle box
inline constexpr double kConveyorLength = 1.6;      // m along the pick frame's x
inline constexpr double kConveyorWidth = 0.8;       // m along the pick frame's y
inline constexpr double kWallThickness = 0.02;      // m, bin walls and bin floor, outside

// The arm's capsule radii (nominal, see above); the checker in tests keeps its own copy.
struct ArmRadii {
  double base = 0.35, shoulder = 0.25, upper_arm = 0.20, elbow = 0.18, forearm = 0.13, wrist = 0.10,
         tool = 0.06;
};

// What a configuration is checked against, per stage.
struct CollisionContext {
  bool carrying = false;         // the carried box hangs under the tool
  bool box_on_conveyor = false;  // the box to pick is still waiting at Cell::pick
  bool target_placed = false;    // the box has been released at its target (an obstacle)
  bool place_stage = false;      // carried box not tested against what is below the target
  bool padded = true;            // free-space moves: arm, tool and carried box padded
};

class CollisionWorld {
 public:
  // `box` is the box being moved (size as placed; `from` set for a regrasp, which removes
  // the placed box at that pose from the obstacles), `to` its target in the bin frame.
  CollisionWorld(const Cell& cell, const Scene& scene, const std::array<double, 3>& box_size,
                 const std::optional<BoxPose>& from, const BoxPose& to, double padding,
                 const ArmRadii& radii = {});
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // nullopt when q is free; otherwise what collides ("forearm vs placed box 3").
  std::optional<std::string> Collision(const Joints& q, const CollisionContext& context) const;
  bool Free(const Joints& q, const CollisionContext& context) const {
    return !Collision(q, context).has_value();
  }
  // The straight joint-space edge a -> b, sampled no further apart than `step` (rad) in any
  // joint (both ends included); nullopt when every sample is free.
  std::optional<std::string> EdgeCollision(const Joints& a, const Joints& b, double step,
                                           const CollisionContext& context) const;

  // The top of the highest obstacle on the bin side (deck, walls, placed boxes), world z.
  double BinTop() const;
  // The same over the square of half-side `radius` around `centre` (world x, y; by bounding
  // boxes); the deck's top where nothing stands there.
  double BinTopNear(const Eigen::Vector3d& centre, double radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jp::exec
