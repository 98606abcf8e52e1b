#include "executor/motion/collision_world.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include "executor/kinematics/opw.h"

namespace jp::exec {
namespace {

enum class ObstacleKind { kFloor, kDeck, kWall, kPlaced, kConveyor, kWaitingBox, kTarget };

struct Obstacle {
  ObstacleKind kind;
  std::string name;
  double top_z = 0;  // world, before the clearance
  std::unique_ptr<fcl::CollisionObjectd> object;
};

enum class PartKind { kBase, kLink, kTool, kCarried };

struct Part {
  PartKind kind;
  std::string name;
  double radius = 0;  // capsules: for placing the wrist capsule's end at the flange
  std::unique_ptr<fcl::CollisionObjectd> object;
};

Eigen::Isometry3d BoxInBin(const BoxPose& pose, double height) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.x, pose.y, pose.z + height / 2);
  t.linear() = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).matrix();
  return t;
}

// A capsule or cylinder (axis along local z, centred) from p0 to p1.
Eigen::Isometry3d AlongSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = (p0 + p1) / 2;
  const Eigen::Vector3d dir = p1 - p0;
  if (dir.norm() > 1e-12) {
    t.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir).matrix();
  }
  return t;
}

bool SamePose(const BoxPose& a, const BoxPose& b) {
  return std::abs(a.x - b.x) < 1e-3 && std::abs(a.y - b.y) < 1e-3 && std::abs(a.z - b.z) < 1e-3 &&
         std::abs(a.yaw - b.yaw) < 1e-3;
}

}  // namespace

struct CollisionWorld::Impl {
  Cell cell;
  std::array<double, 3> box{};
  double target_base_z = 0;  // world
  double bin_top = 0;
  std::vector<Obstacle> obstacles;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  // [0]: nominal, [1]: padded. Order: base, shoulder, upper arm, elbow, forearm, wrist, tool,
  // carried.
  std::array<std::vector<Part>, 2> parts;
  std::array<double, 6> link_lengths{};

  void AddObstacle(ObstacleKind kind, std::string name, const Eigen::Isometry3d& centre,
                   const Eigen::Vector3d& size) {
    const Eigen::Vector3d shrunk =
        (size - Eigen::Vector3d::Constant(2 * kContactClearance)).cwiseMax(1e-4);
    auto geometry = std::make_shared<fcl::Boxd>(shrunk.x(), shrunk.y(), shrunk.z());
    Obstacle o{kind, std::move(name), 0, std::make_unique<fcl::CollisionObjectd>(geometry)};
    o.object->setTransform(centre);
    o.object->computeAABB();
    // The top of the (unshrunk) box: the largest z of its corners.
    double top = -1e9;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1 ? 0.5 : -0.5) * size.x(), (c & 2 ? 0.5 : -0.5) * size.y(),
                                   (c & 4 ? 0.5 : -0.5) * size.z());
      top = std::max(top, (centre * corner).z());
    }
    o.top_z = top;
    obstacles.push_back(std::move(o));
  }

  void AddPart(int set, PartKind kind, std::string name, std::shared_ptr<fcl::CollisionGeometryd> g,
               double radius) {
    parts[set].push_back(
        Part{kind, std::move(name), radius, std::make_unique<fcl::CollisionObjectd>(std::move(g))});
  }

  // Part poses for q (world), in the parts' order.
  std::array<Eigen::Isometry3d, 8> Poses(const Joints& q, int set) const {
    const auto frames = LinkFrames(cell.kinematics, q);
    const Eigen::Isometry3d& base = cell.base;
    const Eigen::Vector3d column_top = base * Eigen::Vector3d(0, 0, cell.kinematics.c1);
    std::array<Eigen::Vector3d, 5> joints{};
    for (int i = 0; i < 4; ++i) joints[i] = base * frames[i + 1].translation();
    const Eigen::Isometry3d flange = base * frames[6];
    const double wrist_r = parts[set][5].radius;
    const double wrist_len = std::max(0.0, cell.kinematics.c4 - wrist_r);
    const Eigen::Vector3d wrist_end = joints[3] + wrist_len * flange.linear().col(2);
    const Eigen::Isometry3d face = flange * cell.tool;
    Eigen::Isometry3d carried = face;
    carried.translation() = face * Eigen::Vector3d(0, 0, box[2] / 2);
    return {AlongSegment(base.translation(), column_top),
            AlongSegment(column_top, joints[0]),
            AlongSegment(joints[0], joints[1]),
            AlongSegment(joints[1], joints[2]),
            AlongSegment(joints[2], joints[3]),
            AlongSegment(joints[3], wrist_end),
            AlongSegment(flange.translation(), face.translation()),
            carried};
  }

  struct Query {
    const Impl* impl;
    const CollisionContext* context;
    const Part* part;
    const Obstacle* hit = nullptr;
  };

  bool Ignored(const Query& q, const Obstacle& o) const {
    if (o.kind == ObstacleKind::kFloor && q.part->kind == PartKind::kBase) return true;
    if (o.kind == ObstacleKind::kWaitingBox && !q.context->box_on_conveyor) return true;
    if (o.kind == ObstacleKind::kTarget && !q.context->target_placed) return true;
    if (q.part->kind == PartKind::kCarried && q.context->place_stage &&
        o.top_z <= target_base_z + 0.005) {
      return true;
    }
    return false;
  }

  static bool Callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
    auto* q = static_cast<Query*>(data);
    if (q->hit != nullptr) return true;
    auto* obstacle = static_cast<const Obstacle*>(o1->getUserData());
    if (obstacle == nullptr) obstacle = static_cast<const Obstacle*>(o2->getUserData());
    if (obstacle == nullptr || q->impl->Ignored(*q, *obstacle)) return false;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(o1, o2, request, result);
    if (result.isCollision()) q->hit = obstacle;
    return q->hit != nullptr;
  }
};

CollisionWorld::CollisionWorld(const Cell& cell, const Scene& scene,
                               const std::array<double, 3>& box_size,
                               const std::optional<BoxPose>& from, const BoxPose& to,
                               double padding, const ArmRadii& radii)
    : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.cell = cell;
  w.box = box_size;
  const double h = box_size[2];
  w.target_base_z = (cell.bin * Eigen::Vector3d(to.x, to.y, to.z)).z();

  // The floor: a slab under world z = 0.
  Eigen::Isometry3d floor = Eigen::Isometry3d::Identity();
  floor.translation() = Eigen::Vector3d(0, 0, -0.5);
  w.AddObstacle(ObstacleKind::kFloor, "floor", floor, Eigen::Vector3d(40, 40, 1));

  // The deck (pallet) or the bin's floor: from the world floor up to the bin frame's z = 0.
  const double sx = scene.bin_size[0], sy = scene.bin_size[1];
  const double deck = cell.bin.translation().z();
  const double rim = cell.bin_walls ? kWallThickness : 0;
  if (deck > 0) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(sx / 2, sy / 2, -deck / 2);
    w.AddObstacle(ObstacleKind::kDeck, cell.bin_walls ? "bin floor" : "pallet deck", cell.bin * t,
                  Eigen::Vector3d(sx + 2 * rim, sy + 2 * rim, deck));
  }
  w.bin_top = (cell.bin * Eigen::Vector3d(0, 0, 0)).z();
  if (cell.bin_walls && cell.wall_height > 0) {
    const double wh = cell.wall_height, t = kWallThickness;
    struct Wall {
      double cx, cy, lx, ly;
      const char* name;
    };
    const Wall walls[] = {{sx / 2, -t / 2, sx + 2 * t, t, "bin wall y-"},
                          {sx / 2, sy + t / 2, sx + 2 * t, t, "bin wall y+"},
                          {-t / 2, sy / 2, t, sy, "bin wall x-"},
                          {sx + t / 2, sy / 2, t, sy, "bin wall x+"}};
    for (const Wall& wall : walls) {
      Eigen::Isometry3d c = Eigen::Isometry3d::Identity();
      c.translation() = Eigen::Vector3d(wall.cx, wall.cy, wh / 2);
      w.AddObstacle(ObstacleKind::kWall, wall.name, cell.bin * c,
                    Eigen::Vector3d(wall.lx, wall.ly, wh));
    }
    w.bin_top = std::max(w.bin_top, (cell.bin * Eigen::Vector3d(0, 0, wh)).z());
  }
  for (std::size_t i = 0; i < scene.placed.size(); ++i) {
    const SceneBox& b = scene.placed[i];
    if (from && SamePose(*from, b.pose)) continue;  // the box being regrasped
    w.AddObstacle(ObstacleKind::kPlaced, "placed box " + std::to_string(i),
                  cell.bin * BoxInBin(b.pose, b.size[2]),
                  Eigen::Vector3d(b.size[0], b.size[1], b.size[2]));
    w.bin_top = std::max(w.bin_top, w.obstacles.back().top_z);
  }
  w.AddObstacle(ObstacleKind::kTarget, "the released box", cell.bin * BoxInBin(to, h),
                Eigen::Vector3d(box_size[0], box_size[1], h));
  // The conveyor: from the floor to the base of the box waiting at the pick pose (world z up;
  // the pick frame's yaw is the box's).
  if (!from) {
    const Eigen::Vector3d top = cell.pick.translation();
    const double belt = top.z() - h;
    Eigen::Isometry3d c = Eigen::Isometry3d::Identity();
    c.linear() = Eigen::AngleAxisd(std::atan2(cell.pick.linear()(1, 0), cell.pick.linear()(0, 0)),
                                   Eigen::Vector3d::UnitZ())
                     .matrix();
    if (belt > 0) {
      c.translation() = top - Eigen::Vector3d(0, 0, h + belt / 2);
      w.AddObstacle(ObstacleKind::kConveyor, "conveyor", c,
                    Eigen::Vector3d(kConveyorLength, kConveyorWidth, belt));
    }
    c.translation() = top - Eigen::Vector3d(0, 0, h / 2);
    w.AddObstacle(ObstacleKind::kWaitingBox, "the box on the conveyor", c,
                  Eigen::Vector3d(box_size[0], box_size[1], h));
  }
  for (Obstacle& o : w.obstacles) {
    o.object->setUserData(&o);
    w.manager.registerObject(o.object.get());
  }
  w.manager.setup();

  // The arm: link lengths from any configuration (they do not depend on q).
  const OpwParams& k = cell.kinematics;
  const double tool_len = cell.tool.translation().norm();
  const double lengths[6] = {k.c1, std::hypot(k.a1, k.b), k.c2, std::abs(k.a2), k.c3, 0};
  for (int set = 0; set < 2; ++set) {
    const double pad = set == 1 ? padding : 0;
    const double rs[6] = {radii.base,  radii.shoulder, radii.upper_arm,
                          radii.elbow, radii.forearm,  radii.wrist};
    const char* names[6] = {"base", "shoulder", "upper arm", "elbow", "forearm", "wrist"};
    for (int i = 0; i < 6; ++i) {
      const double r = rs[i] + pad;
      const double len = i == 5 ? std::max(0.0, k.c4 - (radii.wrist + pad)) : lengths[i];
      w.AddPart(set, i == 0 ? PartKind::kBase : PartKind::kLink, names[i],
                std::make_shared<fcl::Capsuled>(r, std::max(len, 1e-6)), r);
    }
    w.AddPart(set, PartKind::kTool, "tool",
              std::make_shared<fcl::Cylinderd>(radii.tool + pad, std::max(tool_len, 1e-6)),
              radii.tool + pad);
    w.AddPart(
        set, PartKind::kCarried, "carried box",
        std::make_shared<fcl::Boxd>(box_size[0] + 2 * pad, box_size[1] + 2 * pad, h + 2 * pad), 0);
  }
}

CollisionWorld::~CollisionWorld() = default;

double CollisionWorld::BinTop() const { return impl_->bin_top; }

double CollisionWorld::BinTopNear(const Eigen::Vector3d& centre, double radius) const {
  double top = (impl_->cell.bin * Eigen::Vector3d(0, 0, 0)).z();
  for (const Obstacle& o : impl_->obstacles) {
    if (o.kind != ObstacleKind::kPlaced && o.kind != ObstacleKind::kWall) continue;
    const auto& box = o.object->getAABB();
    if (box.min_.x() <= centre.x() + radius && box.max_.x() >= centre.x() - radius &&
        box.min_.y() <= centre.y() + radius && box.max_.y() >= centre.y() - radius) {
      top = std::max(top, o.top_z);
    }
  }
  return top;
}

std::optional<std::string> CollisionWorld::Collision(const Joints& q,
                                                     const CollisionContext& context) const {
  const Impl& w = *impl_;
  const int set = context.padded ? 1 : 0;
  const auto poses = w.Poses(q, set);
  const std::vector<Part>& parts = w.parts[set];
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Part& part = parts[i];
    if (part.kind == PartKind::kCarried && !context.carrying) continue;
    if (part.kind == PartKind::kTool && w.cell.tool.translation().norm() < 1e-6) continue;
    part.object->setTransform(poses[i]);
    part.object->computeAABB();
    Impl::Query query{&w, &context, &part};
    w.manager.collide(part.object.get(), &query, &Impl::Callback);
    if (query.hit != nullptr) return part.name + " vs " + query.hit->name;
  }
  if (context.carrying) {
    // The carried box against the arm's base, shoulder and upper arm (the wrist, forearm and
    // tool are above it by construction).
    const Part& carried = parts.back();
    for (int i = 0; i < 3; ++i) {
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(carried.object.get(), parts[i].object.get(), request, result);
      if (result.isCollision()) return "carried box vs " + parts[i].name;
    }
  }
  return std::nullopt;
}

std::optional<std::string> CollisionWorld::EdgeCollision(const Joints& a, const Joints& b,
                                                         double step,
                                                         const CollisionContext& context) const {
  double longest = 0;
  for (int j = 0; j < 6; ++j) longest = std::max(longest, std::abs(b[j] - a[j]));
  const int n = std::max(1, static_cast<int>(std::ceil(longest / step)));
  for (int i = 0; i <= n; ++i) {
    Joints q{};
    const double u = static_cast<double>(i) / n;
    for (int j = 0; j < 6; ++j) q[j] = a[j] + (b[j] - a[j]) * u;
    if (auto hit = Collision(q, context)) return hit;
  }
  return std::nullopt;
}

}  // namespace jp::exec
