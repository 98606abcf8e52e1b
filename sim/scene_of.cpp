#include <algorithm>

#include "core/stability/mass.h"
#include "sim/simulate.h"

namespace jp::sim {

Scene SceneOf(const Instance& instance, const PackedBin& bin, double metres_per_tick) {
  const std::vector<double> masses = StabilityMasses(instance);
  Scene scene;
  for (int a = 0; a < 3; ++a) {
    scene.container[a] = static_cast<double>(instance.bin().size[a]) * metres_per_tick;
  }
  scene.walls = instance.bin().walls;
  scene.deck = instance.bin().is_pallet();  // only the deck carries weight (DeckOf)
  scene.friction = instance.options().stability.friction;
  std::vector<const Placement*> in_sequence;
  for (const Placement& p : bin.placements) in_sequence.push_back(&p);
  std::stable_sort(
      in_sequence.begin(), in_sequence.end(),
      [](const Placement* a, const Placement* b) { return a->sequence < b->sequence; });
  for (const Placement* p : in_sequence) {
    Body body;
    for (int a = 0; a < 3; ++a) {
      body.lo[a] = static_cast<double>(p->position[a]) * metres_per_tick;
      body.size[a] = static_cast<double>(p->size[a]) * metres_per_tick;
    }
    body.mass = masses[p->item];
    scene.bodies.push_back(body);
  }
  return scene;
}

}  // namespace jp::sim
