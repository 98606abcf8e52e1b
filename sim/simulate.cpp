// The Bullet side of the physics verdict. Every setting is frozen here and by
// tests/sim/simulate_test.cpp; docs/stability.md "Simulation" says why each has its value.
#include "sim/simulate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <btBulletDynamicsCommon.h>

namespace jp::sim {

namespace {

constexpr double kGravity = 9.81;            // m/s^2
constexpr double kStep = 1.0 / 480;          // s, one fixed step, no interpolation
constexpr int kSolverIterations = 40;        // at most, sequential-impulse sweeps per step ...
constexpr double kSolverResidual = 1e-12;    // ... fewer once the squared residual is below this
constexpr double kLift = 0.0002;             // m: each body is dropped from 0.2 mm above its pose
constexpr double kMaxMargin = 0.0005;        // m: collision margin, at most 0.5 mm ...
constexpr double kMarginShare = 0.05;        // ... and at most 5 % of the body's smallest extent
constexpr double kSettledSpeed = 0.002;      // m/s: a body slower than this ...
constexpr double kSettledSpin = 0.02;        // rad/s: ... and turning slower than this is at rest
constexpr int kSettledSteps = 6;             // consecutive steps at rest: the scene has settled
constexpr double kMinSecondsPerBody = 0.02;  // s: at least this long after each drop
constexpr double kMaxSecondsPerBody = 1.0;   // s: at most this long after each drop
constexpr double kSideGap = 0.00025;         // m: side faces stand back this far (see AddBody)
constexpr double kMinFinalSettle = 0.25;     // s: after the last drop, everything free ...
constexpr double kMaxFinalSettle = 2.0;      // ... at most this long
constexpr double kMaxPhaseSettle = 0.5;      // s: settling after each shake phase, at most
constexpr double kShakePhaseSeconds = 0.5;   // s: each of +x, -x, +y, -y
constexpr double kMaxShakeG = 1.0;
constexpr double kMaxExtent = 1000.0;  // m: far beyond any bin, keeps the arithmetic sane

// A fixed-size world: broadphase, solver, the static floor (and walls), the bodies.
class World {
 public:
  explicit World(const Scene& scene) {
    dispatcher_ = std::make_unique<btCollisionDispatcher>(&configuration_);
    world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), &broadphase_, &solver_,
                                                       &configuration_);
    world_->setGravity(btVector3(0, 0, -kGravity));
    btContactSolverInfo& info = world_->getSolverInfo();
    info.m_numIterations = kSolverIterations;
    // Position errors are corrected by split impulse at every depth (Bullet's default applies it
    // only beyond 4 cm and otherwise feeds the error back as velocity, which makes stacks creep
    // and jitter), with no slop, so resting bodies stay at their planned heights.
    info.m_splitImpulse = 1;
    info.m_splitImpulsePenetrationThreshold = -1e-9;
    info.m_linearSlop = 0;
    info.m_erp2 = 0.8;
    info.m_warmstartingFactor = 1.0;
    // Full warm starting carries the last step's impulses over (Bullet's 0.85 lets 1:20 mass
    // ratio columns creep by centimetres); two friction directions per contact point, fixed
    // axes, cached, so friction stays anchored while at rest; the solver stops early once
    // converged, which is what makes 480 Hz affordable (docs/stability.md "Simulation").
    info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD | SOLVER_USE_2_FRICTION_DIRECTIONS |
                        SOLVER_ENABLE_FRICTION_DIRECTION_CACHING |
                        SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION;
    info.m_leastSquaresResidualThreshold = kSolverResidual;
    // Combined friction is the product of both objects' coefficients: sqrt(mu) each gives mu
    // for every pair, the floor and walls included.
    surface_friction_ = std::sqrt(scene.friction);

    const btVector3 c(scene.container[0], scene.container[1], scene.container[2]);
    // The floor reaches a bin's size past each edge, so that what falls off lands and rests; a
    // pallet's deck stands on it, exactly the footprint, so nothing outside it carries weight.
    const double thick = std::max({c.x(), c.y(), c.z(), 0.1});
    const double ground = scene.deck ? -kDeckHeight : 0;
    AddStatic(btVector3(c.x() / 2 + thick, c.y() / 2 + thick, thick / 2),
              btVector3(c.x() / 2, c.y() / 2, ground - thick / 2));
    if (scene.deck) {
      AddStatic(btVector3(c.x() / 2, c.y() / 2, kDeckHeight / 2),
                btVector3(c.x() / 2, c.y() / 2, -kDeckHeight / 2));
    }
    if (scene.walls) {
      const double h = c.z() + thick;
      AddStatic(btVector3(thick / 2, c.y() / 2 + thick, h / 2),
                btVector3(-thick / 2, c.y() / 2, h / 2));
      AddStatic(btVector3(thick / 2, c.y() / 2 + thick, h / 2),
                btVector3(c.x() + thick / 2, c.y() / 2, h / 2));
      AddStatic(btVector3(c.x() / 2, thick / 2, h / 2), btVector3(c.x() / 2, -thick / 2, h / 2));
      AddStatic(btVector3(c.x() / 2, thick / 2, h / 2),
                btVector3(c.x() / 2, c.y() + thick / 2, h / 2));
    }
  }

  ~World() {
    for (int i = world_->getNumCollisionObjects() - 1; i >= 0; --i) {
      world_->removeCollisionObject(world_->getCollisionObjectArray()[i]);
    }
  }

  // A body at its planned pose, `lift` metres higher, at rest.
  void AddBody(const Body& body, double lift) {
    const btVector3 half(body.size[0] / 2, body.size[1] / 2, body.size[2] / 2);
    // Side faces stand back by kSideGap, so neighbours that touch as planned do not press on each
    // other at rest (no contact to solve until one moves that far); bases keep their full size.
    const double gx = std::min(kSideGap, body.size[0] / 20),
                 gy = std::min(kSideGap, body.size[1] / 20);
    auto shape = std::make_unique<btBoxShape>(btVector3(half.x() - gx, half.y() - gy, half.z()));
    // btBoxShape keeps its outer extents and puts the margin inside them.
    const double smallest = std::min({body.size[0], body.size[1], body.size[2]});
    shape->setMargin(std::min(kMaxMargin, kMarginShare * smallest));
    btVector3 inertia(0, 0, 0);
    shape->calculateLocalInertia(body.mass, inertia);
    btTransform pose;
    pose.setIdentity();
    pose.setOrigin(btVector3(body.lo[0], body.lo[1], body.lo[2] + lift) + half);
    btRigidBody::btRigidBodyConstructionInfo info(body.mass, nullptr, shape.get(), inertia);
    info.m_startWorldTransform = pose;
    info.m_friction = surface_friction_;
    info.m_restitution = 0;
    // Bullet's sleeping thresholds are for game units (0.8 m/s); ours mean "at rest".
    info.m_linearSleepingThreshold = kSettledSpeed;
    info.m_angularSleepingThreshold = kSettledSpin;
    auto rigid = std::make_unique<btRigidBody>(info);
    // Boxes barely spin; Bullet's implicit gyroscopic term only feeds noise into resting stacks.
    rigid->setFlags(0);
    world_->addRigidBody(rigid.get());
    shapes_.push_back(std::move(shape));
    bodies_.push_back(std::move(rigid));
    masses_.push_back(body.mass);
    inertias_.push_back(inertia);
  }

  // Steps at least `min_seconds` and until every awake body has been at rest for kSettledSteps
  // steps, or `max_seconds` have passed. Returns the simulated time.
  double Settle(double min_seconds, double max_seconds) {
    const int min_steps = static_cast<int>(std::ceil(min_seconds / kStep));
    const int max_steps = static_cast<int>(std::ceil(max_seconds / kStep));
    int at_rest = 0;
    int steps = 0;
    while (steps < max_steps) {
      Step();
      ++steps;
      at_rest = AllAtRest() ? at_rest + 1 : 0;
      if (steps >= min_steps && at_rest >= kSettledSteps) break;
    }
    return steps * kStep;
  }

  // Steps exactly `seconds` with gravity tilted by a horizontal acceleration (ax, ay) m/s^2:
  // in the load's accelerating frame the inertial force is -m a, which tilted gravity models.
  double Shake(double ax, double ay, double seconds) {
    world_->setGravity(btVector3(ax, ay, -kGravity));
    for (auto& body : bodies_) {
      body->setGravity(world_->getGravity());
      body->activate(true);
    }
    const int steps = static_cast<int>(std::ceil(seconds / kStep));
    for (int i = 0; i < steps; ++i) Step();
    world_->setGravity(btVector3(0, 0, -kGravity));
    for (auto& body : bodies_) {
      body->setGravity(world_->getGravity());
      body->activate(true);
    }
    return steps * kStep;
  }

  // A frozen body is fixed in place (infinite mass, asleep): it holds what touches it, costs the
  // solver nothing, does not join the others' island and cannot creep.
  void Freeze(std::size_t i) {
    btRigidBody& b = *bodies_[i];
    if (b.isStaticObject()) return;
    b.setLinearVelocity(btVector3(0, 0, 0));
    b.setAngularVelocity(btVector3(0, 0, 0));
    b.setMassProps(0, btVector3(0, 0, 0));
    b.updateInertiaTensor();
    b.forceActivationState(ISLAND_SLEEPING);
  }

  void Thaw(std::size_t i) {
    btRigidBody& b = *bodies_[i];
    if (!b.isStaticObject()) return;
    b.setMassProps(masses_[i], inertias_[i]);
    b.updateInertiaTensor();
    b.setLinearVelocity(btVector3(0, 0, 0));
    b.setAngularVelocity(btVector3(0, 0, 0));
    b.forceActivationState(ACTIVE_TAG);
    b.setDeactivationTime(0);
  }

  // Motion of body i from its planned pose (centre, axis-aligned).
  Motion MotionOf(std::size_t i, const Body& planned) const {
    const btTransform& pose = bodies_[i]->getWorldTransform();
    const btVector3 planned_centre(planned.lo[0] + planned.size[0] / 2,
                                   planned.lo[1] + planned.size[1] / 2,
                                   planned.lo[2] + planned.size[2] / 2);
    Motion m;
    m.displacement_mm = (pose.getOrigin() - planned_centre).length() * 1000;
    const btQuaternion q = pose.getRotation();
    const double axis = btVector3(q.x(), q.y(), q.z()).length();
    m.rotation_deg = 2 * std::atan2(axis, std::abs(q.w())) * 180 / M_PI;
    return m;
  }

 private:
  void Step() { world_->stepSimulation(kStep, 0, kStep); }

  bool AllAtRest() const {
    for (const auto& body : bodies_) {
      if (!body->isActive() || body->isStaticObject()) continue;
      if (body->getLinearVelocity().length() > kSettledSpeed) return false;
      if (body->getAngularVelocity().length() > kSettledSpin) return false;
    }
    return true;
  }

  void AddStatic(const btVector3& half, const btVector3& centre) {
    auto shape = std::make_unique<btBoxShape>(half);
    shape->setMargin(kMaxMargin);
    btTransform pose;
    pose.setIdentity();
    pose.setOrigin(centre);
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape.get());
    info.m_startWorldTransform = pose;
    info.m_friction = surface_friction_;
    info.m_restitution = 0;
    auto rigid = std::make_unique<btRigidBody>(info);
    world_->addRigidBody(rigid.get());
    shapes_.push_back(std::move(shape));
    statics_.push_back(std::move(rigid));
  }

  // Declared in construction order; destroyed in reverse, the world first (see ~World).
  btDefaultCollisionConfiguration configuration_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btRigidBody>> statics_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<double> masses_;
  std::vector<btVector3> inertias_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  double surface_friction_ = 0;
};

// Which bodies each body rests on as planned (its top touches the body's base over a positive
// area), from the plan's geometry: what a drop may load.
std::vector<std::vector<int>> SupportsOf(const Scene& scene) {
  constexpr double kTouch = 0.0005;  // m: plans sit on a tick grid, this only absorbs rounding
  const std::vector<Body>& b = scene.bodies;
  std::vector<std::vector<int>> supports(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (std::abs(b[j].lo[2] + b[j].size[2] - b[i].lo[2]) > kTouch) continue;
      bool overlap = true;
      for (int a = 0; a < 2; ++a) {
        overlap = overlap && std::min(b[i].lo[a] + b[i].size[a], b[j].lo[a] + b[j].size[a]) -
                                     std::max(b[i].lo[a], b[j].lo[a]) >
                                 kTouch;
      }
      if (overlap) supports[i].push_back(static_cast<int>(j));
    }
  }
  return supports;
}

bool Finite(double v) { return std::isfinite(v); }

Status Validate(const Scene& scene, const Settings& settings) {
  if (scene.bodies.size() > static_cast<std::size_t>(kMaxBodies)) {
    return Status::InvalidArgument("at most " + std::to_string(kMaxBodies) +
                                   " bodies can be simulated, got " +
                                   std::to_string(scene.bodies.size()));
  }
  for (double c : scene.container) {
    if (!Finite(c) || c <= 0 || c > kMaxExtent) {
      return Status::InvalidArgument("container extents must be in (0, 1000] m");
    }
  }
  if (!Finite(scene.friction) || scene.friction <= 0 || scene.friction > 10) {
    return Status::InvalidArgument("friction must be in (0, 10]");
  }
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
    const Body& b = scene.bodies[i];
    const std::string name = "body " + std::to_string(i);
    for (int a = 0; a < 3; ++a) {
      if (!Finite(b.size[a]) || b.size[a] <= 0 || b.size[a] > kMaxExtent) {
        return Status::InvalidArgument(name + ": size must be in (0, 1000] m");
      }
      if (!Finite(b.lo[a]) || std::abs(b.lo[a]) > kMaxExtent) {
        return Status::InvalidArgument(name + ": position must be within 1000 m");
      }
    }
    if (!Finite(b.mass) || b.mass <= 0) {
      return Status::InvalidArgument(name + ": mass must be > 0");
    }
  }
  if (!Finite(settings.shake_g) || settings.shake_g < 0 || settings.shake_g > kMaxShakeG) {
    return Status::InvalidArgument("shake_g must be in [0, 1]");
  }
  if (!Finite(settings.moved_mm) || settings.moved_mm < 0 || !Finite(settings.moved_deg) ||
      settings.moved_deg < 0) {
    return Status::InvalidArgument("moved thresholds must be >= 0");
  }
  return Status::Ok();
}

bool Moved(const Motion& m, const Settings& settings) {
  return m.displacement_mm > settings.moved_mm || m.rotation_deg > settings.moved_deg;
}

}  // namespace

Result<Report> Simulate(const Scene& scene, const Settings& settings) {
  if (Status s = Validate(scene, settings); !s.ok()) return s;
  const auto start = std::chrono::steady_clock::now();
  Report report;
  World world(scene);
  const std::vector<std::vector<int>> supports = SupportsOf(scene);
  std::vector<char> loaded(scene.bodies.size(), 0);
  for (std::size_t k = 0; k < scene.bodies.size(); ++k) {
    const Body& body = scene.bodies[k];
    // While body k drops, only it and what carries it, down to the floor, move; the rest is
    // frozen in place. The final settle and the shake move everything.
    std::fill(loaded.begin(), loaded.end(), 0);
    // Depth-first over the supports: `unvisited` holds bodies reached but not yet marked.
    std::vector<int> unvisited(supports[k]);
    while (!unvisited.empty()) {
      const int j = unvisited.back();
      unvisited.pop_back();
      if (loaded[j]) continue;
      loaded[j] = 1;
      unvisited.insert(unvisited.end(), supports[j].begin(), supports[j].end());
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (loaded[j]) {
        world.Thaw(j);
      } else {
        world.Freeze(j);
      }
    }
    world.AddBody(body, kLift);
    report.simulated_seconds += world.Settle(kMinSecondsPerBody, kMaxSecondsPerBody);
  }
  for (std::size_t j = 0; j < scene.bodies.size(); ++j) world.Thaw(j);
  report.simulated_seconds += world.Settle(kMinFinalSettle, kMaxFinalSettle);
  const std::size_t n = scene.bodies.size();
  for (std::size_t i = 0; i < n; ++i) {
    report.settle.push_back(world.MotionOf(i, scene.bodies[i]));
    if (Moved(report.settle[i], settings)) report.moved_settle.push_back(static_cast<int>(i));
  }

  if (settings.shake_g > 0) {
    // A unit's shake motion is the largest seen after any phase: one that slides under +x and
    // back under -x still moved.
    report.shake.assign(n, Motion{});
    const double a = settings.shake_g * kGravity;
    const double phases[4][2] = {{a, 0}, {-a, 0}, {0, a}, {0, -a}};
    for (const auto& phase : phases) {
      report.simulated_seconds += world.Shake(phase[0], phase[1], kShakePhaseSeconds);
      report.simulated_seconds += world.Settle(0, kMaxPhaseSettle);
      for (std::size_t i = 0; i < n; ++i) {
        const Motion m = world.MotionOf(i, scene.bodies[i]);
        report.shake[i].displacement_mm =
            std::max(report.shake[i].displacement_mm, m.displacement_mm);
        report.shake[i].rotation_deg = std::max(report.shake[i].rotation_deg, m.rotation_deg);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (Moved(report.shake[i], settings)) report.moved_shake.push_back(static_cast<int>(i));
    }
  }
  report.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace jp::sim
