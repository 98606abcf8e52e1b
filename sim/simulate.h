// A physics verdict on a plan: drop its units one by one, in sequence order, into a rigid-body
// simulation (Bullet Physics), let each settle, then optionally shake the load horizontally, and
// report how far each unit moved. Plain structs here; Bullet stays in sim/*.cpp.
#pragma once

#include <array>
#include <vector>

#include "core/model/instance.h"
#include "core/model/solution.h"
#include "core/model/status.h"

namespace jp::sim {

// SI units throughout: metres, kg, seconds.
struct Body {
  std::array<double, 3> lo{};    // back-left-bottom corner as planned
  std::array<double, 3> size{};  // extents as placed
  double mass = 1;
};

struct Scene {
  std::array<double, 3> container{};  // bin extents; the floor is z = 0
  bool walls = false;                 // side walls (a tote) or none (a pallet)
  // A pallet: the floor is only its deck, the container's footprint (kDeckHeight thick, on the
  // ground), so what overhangs it rests on nothing; false: the floor reaches past the edges.
  bool deck = false;
  double friction = 0.5;     // Coulomb coefficient, as the equilibrium LP's
  std::vector<Body> bodies;  // in sequence order
};

struct Settings {
  double shake_g = 0.2;  // horizontal acceleration of the shake, in g; 0: settle only
  // A unit "moved" when its displacement or rotation exceeds these.
  double moved_mm = 10;
  double moved_deg = 5;
};

struct Motion {
  double displacement_mm = 0;  // of the centre, from the planned pose
  double rotation_deg = 0;     // from the planned orientation
};

struct Report {
  std::vector<Motion> settle;  // per body, after all are dropped and settled
  std::vector<Motion> shake;   // per body, after the shake (empty when shake_g is 0)
  std::vector<int> moved_settle, moved_shake;  // body indices over the thresholds
  double simulated_seconds = 0;
  double wall_seconds = 0;
};

// Bounded: at most kMaxBodies bodies (InvalidArgument beyond), and a fixed simulated time per
// body and per shake phase, so the wall time is bounded by the scene's size.
inline constexpr int kMaxBodies = 5000;
inline constexpr double kDeckHeight = 0.144;  // m, a EUR pallet's: where what falls off lands
Result<Report> Simulate(const Scene& scene, const Settings& settings);

// A plan's bin as a scene: `metres_per_tick` from the order's tick grid; masses as the
// stability rules take them (core/stability/mass.h); friction from the order's options.
Scene SceneOf(const Instance& instance, const PackedBin& bin, double metres_per_tick);

}  // namespace jp::sim
