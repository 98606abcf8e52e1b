// The pick-place stages of MoveIt Task Constructor for one box (see Run below), each a
// time-parameterised segment; free-space edges are checked straight in joint space and replaced
// by an OMPL RRT-Connect path (shortcut) when they collide. Consecutive stages are then blended
// into chains (TryChain) where the blended sweep passes the same checks.
//
// Grasp: the cup on the box's top-face centre, the tool z axis pointing down (world -z) and the
// tool x axis along the box's x axis. The conveyor delivers each box already in its planned
// orientation (the plan's choice of which side is up; Cell::pick's x axis is the box's x), so
// the only rotation the arm makes is the yaw from the pick frame to the target's yaw; a box is
// symmetric under a half turn, so at the pick and at the place the tool takes whichever of yaw
// and yaw + pi is nearer the previous configuration.
#include "executor/motion/arm_motion_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "executor/kinematics/opw.h"
#include "executor/motion/collision_world.h"

namespace jp::exec {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

constexpr double kPi = 3.14159265358979323846;
// A straight move is refined this many halvings deep at most (0.25 m / 2^12 = 0.06 mm).
constexpr int kMaxRefineDepth = 12;
// A jump larger than kMaxKnotJump (rad) between IK solutions of poses less than kJumpSpan (m)
// apart is a branch change or a singularity: the straight line cannot be followed there.
constexpr double kMaxKnotJump = 1.0;
constexpr double kJumpSpan = 0.05;

double MaxJointDelta(const Joints& a, const Joints& b) {
  double m = 0;
  for (int j = 0; j < 6; ++j) m = std::max(m, std::abs(b[j] - a[j]));
  return m;
}

Joints Lerp(const Joints& a, const Joints& b, double u) {
  Joints q{};
  for (int j = 0; j < 6; ++j) q[j] = a[j] + (b[j] - a[j]) * u;
  return q;
}

// The cup face pose (world) over a box top at `top` with the box's world yaw.
Eigen::Isometry3d GraspPose(const Eigen::Vector3d& top, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))
                   .matrix();
  t.translation() = top;
  return t;
}

double Yaw(const Eigen::Isometry3d& frame) {
  return std::atan2(frame.linear()(1, 0), frame.linear()(0, 0));
}

std::string Where(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f) m", p.x(), p.y(), p.z());
  return buf;
}

// RRT-Connect needs no projections. RealVectorStateSpace's default ones are random Eigen
// matrices, and Eigen's templates inside OMPL then bind to another library's copies (KDL's in
// the test binary); under AddressSanitizer Eigen allocates differently (no malloc alignment
// assumed), so memory allocated by one copy was freed by the other. Registering none avoids it.
class JointSpace : public ob::RealVectorStateSpace {
 public:
  JointSpace() : ob::RealVectorStateSpace(6) {}
  void registerProjections() override {}
};

// OMPL's motion check as the world's swept check (OMPL's own discretisation is by state-space
// distance, not by the largest joint step).
class SweptMotionValidator : public ob::MotionValidator {
 public:
  using EdgeFree = std::function<bool(const Joints&, const Joints&)>;
  SweptMotionValidator(const ob::SpaceInformationPtr& si, EdgeFree edge_free, double step)
      : ob::MotionValidator(si), edge_free_(std::move(edge_free)), step_(step) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = edge_free_(ToJoints(s1), ToJoints(s2));
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const Joints a = ToJoints(s1), b = ToJoints(s2);
    const int n = std::max(1, static_cast<int>(std::ceil(MaxJointDelta(a, b) / step_)));
    Joints previous = a;
    for (int i = 1; i <= n; ++i) {
      const double u = static_cast<double>(i) / n;
      const Joints q = Lerp(a, b, u);
      if (!edge_free_(previous, q)) {
        last_valid.second = static_cast<double>(i - 1) / n;
        if (last_valid.first != nullptr) {
          si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
        }
        invalid_++;
        return false;
      }
      previous = q;
    }
    valid_++;
    return true;
  }

  static Joints ToJoints(const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    Joints q{};
    for (int j = 0; j < 6; ++j) q[j] = v->values[j];
    return q;
  }

 private:
  EdgeFree edge_free_;
  double step_;
};

// One PlanMove: the world, the accumulating segments and their clock.
class MovePlanning {
 public:
  MovePlanning(const ArmMotionParams& params, const Cell& cell, const Scene& scene,
               const MoveRequest& request)
      : params_(params),
        cell_(cell),
        request_(request),
        world_(cell, scene, request.box_size, request.from, request.to, params.padding) {
    const OpwParams& k = cell.kinematics;
    const auto& b = request.box_size;
    const double reach = std::abs(k.a1) + k.c2 + std::abs(k.a2) + k.c3 + k.c4 +
                         cell.tool.translation().norm() + std::sqrt(b[0] * b[0] + b[1] * b[1]);
    free_step_ = std::min(params.collision_step, params.padding / reach);
    if (!(free_step_ > 0)) free_step_ = params.collision_step;
    // The farthest point of the carried box from the cup face centre (a tilt moves it most).
    half_diagonal_ = std::sqrt(0.25 * (b[0] * b[0] + b[1] * b[1]) + b[2] * b[2]);
    time_ = request.start_time;
  }

  Result<MovePlan> Run();
  // PlanRetreat: only the retreat from request.start.
  Result<MovePlan> RunRetreat();

 private:
  // The flange in the robot's base frame for a cup face pose in world.
  Eigen::Isometry3d Flange(const Eigen::Isometry3d& face) const {
    return cell_.base.inverse() * face * cell_.tool.inverse();
  }
  Eigen::Isometry3d Face(const Joints& q) const {
    return cell_.base * ForwardKinematics(cell_.kinematics, q) * cell_.tool;
  }
  std::optional<Joints> Ik(const Eigen::Isometry3d& face, const Joints& previous) const {
    return NearestSolution(cell_.kinematics, cell_.limits, Flange(face), previous);
  }
  // IK over a box top at `top` with world yaw `yaw` or yaw + pi, nearest `previous`.
  Result<std::pair<Joints, Eigen::Isometry3d>> IkOverBox(const char* stage, const char* what,
                                                         const Eigen::Vector3d& top, double yaw,
                                                         const Joints& previous) const {
    std::optional<std::pair<Joints, Eigen::Isometry3d>> best;
    for (double y : {yaw, yaw + kPi}) {
      const Eigen::Isometry3d face = GraspPose(top, y);
      const auto q = Ik(face, previous);
      if (q && (!best || MaxJointDelta(*q, previous) < MaxJointDelta(best->first, previous))) {
        best.emplace(*q, face);
      }
    }
    if (!best) {
      return Status::FailedPrecondition(std::string(stage) + ": unreachable: no IK solution " +
                                        "within the joint limits for the " + what + " at " +
                                        Where(top));
    }
    return *best;
  }

  Status Collides(const char* stage, const std::string& what) const {
    return Status::FailedPrecondition(std::string(stage) + ": collision: " + what);
  }

  // A free-space move a -> b: the straight joint-space edge, else RRT-Connect.
  Result<std::vector<Joints>> Connect(const char* stage, const Joints& a, const Joints& b,
                                      const CollisionContext& context);
  // A straight Cartesian move of the cup face from `from` (at configuration q0) to `to` (same
  // orientation): the knots after q0.
  Result<std::vector<Joints>> Straight(const char* stage, const Joints& q0,
                                       const Eigen::Isometry3d& from, const Eigen::Isometry3d& to,
                                       const CollisionContext& context, double tolerance);
  // A straight vertical move away from contact: loose and padded, or where that collides
  // (next to a taller neighbour) strict and unpadded.
  Result<std::vector<Joints>> StraightFree(const char* stage, const Joints& q0,
                                           const Eigen::Isometry3d& from,
                                           const Eigen::Isometry3d& to, CollisionContext context) {
    context.padded = true;
    auto loose = Straight(stage, q0, from, to, context, params_.free_tolerance);
    if (loose.ok()) return loose;
    context.padded = false;
    return Straight(stage, q0, from, to, context, params_.cartesian_tolerance);
  }
  // A straight retreat up from `start` (the cup on a released box, nothing carried): to
  // safe_height above the highest obstacle on the bin side (the cup is the lowest point now),
  // or with lower_transfers the lowest height from which the direct edge to `next` is free;
  // the knots from `start`.
  Result<std::vector<Joints>> RetreatFrom(const Joints& start, const std::optional<Joints>& next,
                                          const CollisionContext& context);
  bool Refine(const Joints& qa, double ua, const Joints& qb, double ub,
              const Eigen::Isometry3d& from, const Eigen::Isometry3d& to, int depth,
              std::vector<Joints>& out) const;

  void Add(Segment s) {
    time_ += s.Duration();
    plan_.segments.push_back(std::move(s));
  }
  // One stage's part of a chain: its knots (the first is the previous leg's last, or the
  // chain's start) and how its edges are collision-checked.
  struct Line {
    Eigen::Isometry3d from, to;  // cup face poses, the same orientation
  };
  struct Leg {
    Stage stage;
    std::vector<Joints> knots;
    CollisionContext context;
    bool carrying;
    // A strict straight move near contact: blended, its samples with the cup face below
    // strict_below_z (world) must stay within cartesian_tolerance of the line (as its
    // rest-to-rest edges do).
    std::optional<Line> strict;
    double strict_below_z = 0;
  };
  // Consecutive legs as one blended path (trajectory.h: Blend) from rest to rest, cut into one
  // segment per stage on the controller's clock, when its sampled sweep is free (and strict
  // legs stay on their lines): then true and the segments are added. False (nothing added)
  // otherwise or with ArmMotionParams::blend off.
  bool TryChain(const std::vector<Leg>& legs);
  // TryChain, else rest-to-rest segments leg by leg.
  void AddChain(const std::vector<Leg>& legs) {
    if (TryChain(legs)) return;
    if (params_.blend) ++plan_.unblended;
    for (const Leg& leg : legs) AddMove(leg.stage, leg.knots, leg.carrying);
  }
  // What is wrong with the blended path first (a collision, or a strict leg off its line),
  // each sample checked in the context of the edge it is on (edge_leg: the leg of each edge),
  // samples no further apart in any joint than that context's step (free_step_ padded,
  // collision_step not).
  std::optional<std::string> BlendProblem(const BlendedPath& path,
                                          const std::vector<std::size_t>& edge_leg,
                                          const std::vector<Leg>& legs) const;
  // The cup face's distance from the line plus its tilt times the carried box's half diagonal.
  double OffLine(const Joints& q, const Line& line) const {
    const Eigen::Isometry3d actual = Face(q);
    const Eigen::Vector3d direction =
        (line.to.translation() - line.from.translation()).normalized();
    const Eigen::Vector3d off = actual.translation() - line.from.translation();
    const double tilt = Eigen::AngleAxisd(actual.linear().transpose() * line.from.linear()).angle();
    return (off - off.dot(direction) * direction).norm() + tilt * half_diagonal_;
  }
  void AddMove(Stage stage, std::vector<Joints> knots, bool carrying) {
    Add(TimeParameterise(stage, cell_.limits, std::move(knots), time_, carrying));
  }

  const ArmMotionParams& params_;
  const Cell& cell_;
  const MoveRequest& request_;
  CollisionWorld world_;
  double free_step_ = 0;
  double half_diagonal_ = 0;
  double tolerance_ = 0;  // of the straight move being refined
  double time_ = 0;
  MovePlan plan_;
};

std::optional<std::string> MovePlanning::BlendProblem(const BlendedPath& path,
                                                      const std::vector<std::size_t>& edge_leg,
                                                      const std::vector<Leg>& legs) const {
  double fastest = 0;  // rad/s, any joint
  for (const MotionPoint& p : path.points) {
    for (double v : p.velocity) fastest = std::max(fastest, std::abs(v));
  }
  const Segment whole = Cut(path, 0, path.Duration(), Stage::kTransfer, 0, false, {});
  const double end = path.Duration();
  // Every controller period (the instants the cut segments are sampled at: their starts lie
  // on the chain's controller clock), subdivided where the step needs it.
  const double period = 1 / cell_.rate_hz;
  for (long k = 0;; ++k) {
    const double t0 = static_cast<double>(k) * period;
    const double t1 = std::min(end, t0 + period);
    int pieces = 1;
    if (fastest > 0 && t1 > t0) {
      pieces = std::max(1, static_cast<int>(std::ceil((t1 - t0) * fastest / free_step_)));
    }
    for (int i = 0; i < pieces; ++i) {
      const double t = std::min(end, t0 + (t1 - t0) * i / pieces);
      // Edge e (0-based) runs between knots e and e + 1, nearest them at knot_times[e], [e + 1].
      const auto next = std::upper_bound(path.knot_times.begin(), path.knot_times.end(), t);
      const std::size_t e =
          std::clamp<std::size_t>(static_cast<std::size_t>(next - path.knot_times.begin()), 1,
                                  edge_leg.size()) -
          1;
      const Leg& leg = legs[edge_leg[e]];
      const CollisionContext& context = leg.context;
      const Joints q = Evaluate(whole, t);
      if (leg.strict && Face(q).translation().z() < leg.strict_below_z &&
          OffLine(q, *leg.strict) > params_.cartesian_tolerance) {
        return std::string(StageName(leg.stage)) + ": off the strict line";
      }
      if (auto hit = world_.Collision(q, context)) return hit;
    }
    if (t1 >= end) return world_.Collision(whole.points.back().q, legs.back().context);
  }
}

bool MovePlanning::TryChain(const std::vector<Leg>& legs) {
  if (!params_.blend) return false;
  // The chain's knots without repeats, the leg of each edge and the knot ending each stage.
  std::vector<Joints> knots;
  std::vector<std::size_t> edge_leg, stage_end;
  for (std::size_t l = 0; l < legs.size(); ++l) {
    for (const Joints& q : legs[l].knots) {
      if (knots.empty()) knots.push_back(q);
      else if (q != knots.back()) {
        knots.push_back(q);
        edge_leg.push_back(l);
      }
    }
    const bool last_of_stage = l + 1 == legs.size() || legs[l + 1].stage != legs[l].stage;
    if (last_of_stage) stage_end.push_back(knots.size() - 1);
  }
  const auto path = Blend(cell_.limits, knots);
  if (!path || path->knot_times.size() != knots.size() || BlendProblem(*path, edge_leg, legs)) {
    return false;
  }
  // Cuts at the knots ending each stage, on the controller's clock (whole periods from the
  // chain's start), so every segment but the chain's last spans whole periods and its samples
  // are evenly spaced.
  std::vector<double> cuts = {0};
  std::vector<std::size_t> cut_leg;  // a leg of the stage each piece belongs to
  std::size_t leg = 0;
  for (std::size_t k = 0; k < stage_end.size(); ++k) {
    const bool last = k + 1 == stage_end.size();
    const double t =
        last ? path->Duration()
             : std::round(path->knot_times[stage_end[k]] * cell_.rate_hz) / cell_.rate_hz;
    // A stage shorter than a period: not worth a segment of its own.
    if (!(t > cuts.back()) || (!last && !(t < path->Duration()))) return false;
    cuts.push_back(t);
    cut_leg.push_back(leg);
    while (leg < legs.size() && legs[leg].stage == legs[cut_leg.back()].stage) ++leg;
  }
  const double start = time_;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    std::vector<Joints> via;
    for (std::size_t l = cut_leg[k]; l < legs.size() && legs[l].stage == legs[cut_leg[k]].stage;
         ++l) {
      via.insert(via.end(), legs[l].knots.begin() + (via.empty() ? 0 : 1), legs[l].knots.end());
    }
    Segment s = Cut(*path, cuts[k], cuts[k + 1], legs[cut_leg[k]].stage, start + cuts[k],
                    legs[cut_leg[k]].carrying, std::move(via));
    time_ = start + cuts[k + 1];
    plan_.segments.push_back(std::move(s));
  }
  return true;
}

Result<std::vector<Joints>> MovePlanning::Connect(const char* stage, const Joints& a,
                                                  const Joints& b,
                                                  const CollisionContext& context) {
  if (auto hit = world_.Collision(a, context)) return Collides(stage, "at the start: " + *hit);
  if (auto hit = world_.Collision(b, context)) return Collides(stage, "at the goal: " + *hit);
  const auto direct = world_.EdgeCollision(a, b, free_step_, context);
  if (!direct) return std::vector<Joints>{a, b};

  ++plan_.rrt_calls;
  auto space = std::make_shared<JointSpace>();
  ob::RealVectorBounds bounds(6);
  for (int j = 0; j < 6; ++j) {
    bounds.setLow(j, cell_.limits.lower[j]);
    bounds.setHigh(j, cell_.limits.upper[j]);
  }
  space->setBounds(bounds);
  og::SimpleSetup setup(space);
  const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
  setup.setStateValidityChecker([this, &context](const ob::State* s) {
    return world_.Free(SweptMotionValidator::ToJoints(s), context);
  });
  const double step = free_step_;
  si->setMotionValidator(std::make_shared<SweptMotionValidator>(
      si,
      [this, &context, step](const Joints& p, const Joints& q) {
        return !world_.EdgeCollision(p, q, step, context).has_value();
      },
      step));
  setup.setPlanner(std::make_shared<og::RRTConnect>(si));
  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  for (int j = 0; j < 6; ++j) {
    start[j] = a[j];
    goal[j] = b[j];
  }
  setup.setStartAndGoalStates(start, goal);
  const ob::PlannerStatus solved = setup.solve(params_.rrt_seconds);
  if (solved != ob::PlannerStatus::EXACT_SOLUTION) {
    char budget[32];
    std::snprintf(budget, sizeof budget, "%g s", params_.rrt_seconds);
    return Collides(stage, "the direct path hits " + *direct +
                               " and RRT-Connect found no free path within " + budget);
  }
  og::PathGeometric path = setup.getSolutionPath();
  og::PathSimplifier simplifier(si);
  simplifier.reduceVertices(path);
  simplifier.shortcutPath(path);
  simplifier.reduceVertices(path);
  std::vector<Joints> knots;
  for (const ob::State* s : path.getStates()) knots.push_back(SweptMotionValidator::ToJoints(s));
  knots.front() = a;  // exactly the ends (OMPL copies them; no rounding is wanted here)
  knots.back() = b;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {  // the returned path, rechecked
    if (auto hit = world_.EdgeCollision(knots[i], knots[i + 1], free_step_, context)) {
      return Collides(stage, "the sampled path hits " + *hit);
    }
  }
  return knots;
}

bool MovePlanning::Refine(const Joints& qa, double ua, const Joints& qb, double ub,
                          const Eigen::Isometry3d& from, const Eigen::Isometry3d& to, int depth,
                          std::vector<Joints>& out) const {
  auto ideal = [&](double u) {
    Eigen::Isometry3d p = from;
    p.translation() = from.translation() + (to.translation() - from.translation()) * u;
    return p;
  };
  const Eigen::Vector3d direction = (to.translation() - from.translation()).normalized();
  double deviation = 0;
  for (double f : {0.25, 0.5, 0.75}) {
    const Eigen::Isometry3d actual = Face(Lerp(qa, qb, f));
    const Eigen::Isometry3d wanted = ideal(ua + (ub - ua) * f);
    const double tilt = Eigen::AngleAxisd(actual.linear().transpose() * wanted.linear()).angle();
    // Off the line, not behind or ahead on it: the timing along the line does not matter.
    const Eigen::Vector3d off = actual.translation() - wanted.translation();
    const double along = off.dot(direction);
    deviation = std::max(deviation, (off - along * direction).norm() + tilt * half_diagonal_);
  }
  if (deviation <= tolerance_) {
    out.push_back(qb);
    return true;
  }
  if (depth >= kMaxRefineDepth) return false;
  const double um = (ua + ub) / 2;
  const auto qm = Ik(ideal(um), qa);
  const double span = (um - ua) * (to.translation() - from.translation()).norm();
  if (!qm || (span < kJumpSpan && MaxJointDelta(*qm, qa) > kMaxKnotJump)) return false;
  return Refine(qa, ua, *qm, um, from, to, depth + 1, out) &&
         Refine(*qm, um, qb, ub, from, to, depth + 1, out);
}

Result<std::vector<Joints>> MovePlanning::Straight(const char* stage, const Joints& q0,
                                                   const Eigen::Isometry3d& from,
                                                   const Eigen::Isometry3d& to,
                                                   const CollisionContext& context,
                                                   double tolerance) {
  tolerance_ = tolerance;
  const double length = (to.translation() - from.translation()).norm();
  const int pieces = std::max(1, static_cast<int>(std::ceil(length / params_.cartesian_step)));
  std::vector<Joints> knots;
  Joints previous = q0;
  double u_previous = 0;
  for (int i = 1; i <= pieces; ++i) {
    const double u = static_cast<double>(i) / pieces;
    Eigen::Isometry3d pose = from;
    pose.translation() = from.translation() + (to.translation() - from.translation()) * u;
    // Walk the line in steps under kJumpSpan so the branch is followed continuously.
    std::optional<Joints> q = previous;
    const int steps = std::max(1, static_cast<int>(std::ceil(length / pieces / kJumpSpan)));
    for (int k = 1; k <= steps && q; ++k) {
      const double uk = u_previous + (u - u_previous) * k / steps;
      Eigen::Isometry3d at = from;
      at.translation() = from.translation() + (to.translation() - from.translation()) * uk;
      const auto next = Ik(at, *q);
      if (!next) {
        return Status::FailedPrecondition(std::string(stage) +
                                          ": unreachable: no IK solution within the joint " +
                                          "limits at " + Where(at.translation()));
      }
      if (MaxJointDelta(*next, *q) > kMaxKnotJump) q.reset();
      else q = next;
    }
    if (!q || !Refine(previous, u_previous, *q, u, from, to, 0, knots)) {
      return Status::FailedPrecondition(std::string(stage) +
                                        ": unreachable: the straight line passes a singularity " +
                                        "or a branch change near " + Where(pose.translation()));
    }
    previous = *q;
    u_previous = u;
  }
  Joints a = q0;
  for (const Joints& b : knots) {
    if (auto hit = world_.EdgeCollision(a, b, params_.collision_step, context)) {
      return Collides(stage, *hit);
    }
    a = b;
  }
  return knots;
}

Result<std::vector<Joints>> MovePlanning::RetreatFrom(const Joints& start,
                                                      const std::optional<Joints>& next,
                                                      const CollisionContext& context) {
  const Eigen::Isometry3d face = Face(start);
  auto at = [&](double z) {
    Eigen::Isometry3d p = face;
    p.translation().z() = z;
    return p;
  };
  const double low = face.translation().z() + cell_.approach_height;
  double z = std::max(world_.BinTop() + cell_.safe_height + params_.retreat_extra, low);
  while (z > low && !Ik(at(z), start)) z = std::max(low, z - 0.02);
  if (params_.lower_transfers && next) {
    CollisionContext free = context;
    free.padded = true;
    constexpr int kTries = 6;
    for (int k = 0; k < kTries; ++k) {
      const double zk = low + (z - low) * k / kTries;
      const auto q = Ik(at(zk), start);
      if (q && world_.Free(*q, free) && !world_.EdgeCollision(*q, *next, free_step_, free)) {
        z = zk;
        break;
      }
    }
  }
  auto knots = Straight("retreat", start, face, at(z), context, params_.free_tolerance);
  if (!knots.ok()) return knots.status();
  knots->insert(knots->begin(), start);
  return knots;
}

Result<MovePlan> MovePlanning::RunRetreat() {
  const CollisionContext leaving{.padded = false};
  auto retreat = RetreatFrom(request_.start, std::nullopt, leaving);
  if (!retreat.ok()) return retreat.status();
  plan_.end = retreat->back();
  AddChain({{Stage::kRetreat, std::move(*retreat), leaving, false}});
  return std::move(plan_);
}

// [retreat from the last release ->] pick (or regrasp) -> lift -> transfer -> approach ->
// place -> release [-> retreat].
Result<MovePlan> MovePlanning::Run() {
  const auto& size = request_.box_size;
  for (double d : size) {
    if (!(d > 0)) return Status::InvalidArgument("box_size: every side must be > 0");
  }
  const double h = size[2];
  const bool regrasp = request_.from.has_value();
  const Stage first = regrasp ? Stage::kRegrasp : Stage::kPick;
  const char* first_name = StageName(first);

  // Where the box is (its top-face centre and world yaw) and where it goes.
  Eigen::Vector3d grasp_top;
  double grasp_yaw;
  if (regrasp) {
    const BoxPose& f = *request_.from;
    grasp_top = cell_.bin * Eigen::Vector3d(f.x, f.y, f.z + h);
    grasp_yaw = Yaw(cell_.bin) + f.yaw;
  } else {
    grasp_top = cell_.pick.translation();
    grasp_yaw = Yaw(cell_.pick);
  }
  const BoxPose& to = request_.to;
  const Eigen::Vector3d place_top = cell_.bin * Eigen::Vector3d(to.x, to.y, to.z + h);
  const double place_yaw = Yaw(cell_.bin) + to.yaw;

  // The transfer heights of the cup face, per side: the carried box's base safe_height above
  // the highest obstacle there (bin side: deck or walls and the placed boxes; pick side: the
  // conveyor under the waiting box; a regrasp is on the bin side at both ends). The transfer
  // between them is a swept-checked joint-space move.
  const double approach = cell_.approach_height;
  const double bin_side = world_.BinTop() + h + cell_.safe_height;
  double lift_z =
      std::max(regrasp ? bin_side : grasp_top.z() + cell_.safe_height, grasp_top.z() + approach);
  double over_z = std::max(bin_side, place_top.z() + approach);
  auto above = [](const Eigen::Isometry3d& face, double z) {
    Eigen::Isometry3d p = face;
    p.translation().z() = z;
    return p;
  };

  CollisionContext free_move{.carrying = false, .box_on_conveyor = !regrasp};
  CollisionContext near_contact = free_move;
  near_contact.padded = false;

  // pick: to approach_height above the box top (free space), straight down onto it, vacuum.
  auto grasp = IkOverBox(first_name, "grasp", grasp_top, grasp_yaw, request_.start);
  if (!grasp.ok()) return grasp.status();
  const Eigen::Isometry3d grasp_face = grasp->second;
  // Where the arm cannot reach that high (a tall stack near the edge of its reach), the
  // height comes down in 2 cm steps, not below approach height; the swept collision checks
  // still decide whether the moves are free.
  while (lift_z > grasp_top.z() + approach && !Ik(above(grasp_face, lift_z), grasp->first)) {
    lift_z = std::max(grasp_top.z() + approach, lift_z - 0.02);
  }
  auto reachable_over = [&](double z) {
    for (double y : {place_yaw, place_yaw + kPi}) {
      if (Ik(GraspPose({place_top.x(), place_top.y(), z}, y), grasp->first)) return true;
    }
    return false;
  };
  while (over_z > place_top.z() + approach && !reachable_over(over_z)) {
    over_z = std::max(place_top.z() + approach, over_z - 0.02);
  }
  const Eigen::Isometry3d pre_grasp_face = above(grasp_face, grasp_top.z() + approach);
  const auto pre_grasp = Ik(pre_grasp_face, grasp->first);
  if (!pre_grasp) {
    return Status::FailedPrecondition(
        std::string(first_name) + ": unreachable: no IK solution within the joint limits " +
        "for the pre-grasp at " + Where(pre_grasp_face.translation()));
  }
  std::vector<Leg> pick_legs;
  Joints pick_from = request_.start;
  if (request_.retreat_first) {
    CollisionContext leaving = free_move;
    leaving.padded = false;
    auto retreat = RetreatFrom(request_.start, *pre_grasp, leaving);
    if (!retreat.ok()) return retreat.status();
    pick_from = retreat->back();
    pick_legs.push_back({Stage::kRetreat, std::move(*retreat), leaving, false});
  }
  auto to_pre_grasp = Connect(first_name, pick_from, *pre_grasp, free_move);
  if (!to_pre_grasp.ok()) return to_pre_grasp.status();
  // The cup comes down inside the box's top: only the end pose needs to be exact.
  const double loose = params_.free_tolerance, strict = params_.cartesian_tolerance;
  auto down = Straight(first_name, *pre_grasp, pre_grasp_face, grasp_face, near_contact, loose);
  if (!down.ok()) return down.status();
  const Joints at_grasp = down->back();
  down->insert(down->begin(), *pre_grasp);
  pick_legs.push_back({first, std::move(*to_pre_grasp), free_move, false});
  pick_legs.push_back({first, std::move(*down), near_contact, false});
  AddChain(pick_legs);
  Add(Dwell(first, at_grasp, cell_.pick_seconds, time_, false));

  // The approach is padded and loose while the box's base is clear of what stands around the
  // target, strict and unpadded below that (beside taller neighbours).
  const double reach =
      0.5 * std::hypot(size[0], size[1]) + params_.padding + params_.free_tolerance;
  const double clear_z = world_.BinTopNear(place_top, reach) + h + params_.padding + 0.01;
  const double retreat_z = over_z;
  CollisionContext carrying_free{.carrying = true, .padded = true};
  if (params_.lower_transfers && !regrasp) {
    // The lowest pair of heights (lift over the pick, arrival over the target), from just
    // clear of the conveyor and of the target's neighbours up to the safe heights, whose
    // direct transfer edge is free.
    const double low_l = grasp_top.z() + approach;
    const double low_o = std::clamp(clear_z, place_top.z() + approach, over_z);
    constexpr int kTries = 6;
    for (int k = 0; k < kTries; ++k) {
      const double f = static_cast<double>(k) / kTries;
      const double zl = low_l + (lift_z - low_l) * f, zo = low_o + (over_z - low_o) * f;
      const auto ql = Ik(above(grasp_face, zl), at_grasp);
      if (!ql) continue;
      auto qo = IkOverBox("transfer", "place", {place_top.x(), place_top.y(), zo}, place_yaw, *ql);
      if (!qo.ok() || !world_.Free(*ql, carrying_free) ||
          world_.EdgeCollision(*ql, qo->first, free_step_, carrying_free)) {
        continue;
      }
      lift_z = zl;
      over_z = zo;
      break;
    }
  }

  // lift: straight up to the transfer height, carrying.
  CollisionContext carrying_contact{.carrying = true, .padded = false};
  const Eigen::Isometry3d clear_face = above(grasp_face, grasp_top.z() + approach);
  const Eigen::Isometry3d lifted_face = above(grasp_face, lift_z);
  // From the conveyor nothing stands beside the box: loose throughout. From among neighbours
  // (a regrasp) strict until the box is approach_height clear.
  auto lift = Straight("lift", at_grasp, grasp_face, regrasp ? clear_face : lifted_face,
                       carrying_contact, regrasp ? strict : loose);
  if (!lift.ok()) return lift.status();
  if (regrasp && lift_z > clear_face.translation().z()) {
    auto rest = StraightFree("lift", lift->back(), clear_face, lifted_face, carrying_contact);
    if (!rest.ok()) return rest.status();
    lift->insert(lift->end(), rest->begin(), rest->end());
  }
  lift->insert(lift->begin(), at_grasp);
  const Joints lifted = lift->back();

  // transfer: free space to above the target at the transfer height.
  auto over_target =
      IkOverBox("transfer", "place", Eigen::Vector3d(place_top.x(), place_top.y(), over_z),
                place_yaw, lifted);
  if (!over_target.ok()) return over_target.status();
  const Eigen::Isometry3d over_face = over_target->second;
  auto transfer = Connect("transfer", lifted, over_target->first, carrying_free);
  if (!transfer.ok()) return transfer.status();

  // approach: straight down to approach_height above the placement.
  const Eigen::Isometry3d pre_place_face = above(over_face, place_top.z() + approach);
  const double split_z = std::clamp(clear_z, place_top.z() + approach, over_z);
  const Eigen::Isometry3d split_face = above(over_face, split_z);
  // Padded and loose above split_z, strict and unpadded below it (near the neighbours the box
  // stays on the line, blended or not: see the chains below).
  CollisionContext padded_carry{.carrying = true, .padded = true};
  Result<std::vector<Joints>> upper = std::vector<Joints>{};
  Result<std::vector<Joints>> lower = std::vector<Joints>{};
  if (split_z < over_z) {
    upper = Straight("approach", over_target->first, over_face, split_face, padded_carry,
                     params_.free_tolerance);
  }
  if (upper.ok() && split_z > place_top.z() + approach) {
    const Joints from_q = upper->empty() ? over_target->first : upper->back();
    lower = Straight("approach", from_q, split_face, pre_place_face, carrying_contact,
                     params_.cartesian_tolerance);
  }
  Eigen::Isometry3d lower_from = split_face;
  if (!upper.ok() || !lower.ok()) {  // strict and unpadded all the way
    lower_from = over_face;
    upper = std::vector<Joints>{};
    lower = Straight("approach", over_target->first, over_face, pre_place_face, carrying_contact,
                     params_.cartesian_tolerance);
  }
  if (!lower.ok()) return lower.status();
  upper->insert(upper->begin(), over_target->first);
  const Joints above_split = upper->back();
  const Joints pre_place = lower->empty() ? above_split : lower->back();
  if (!lower->empty()) lower->insert(lower->begin(), above_split);

  // place: straight down until the box's base is at the target z (not tested against the
  // surface it is put down on).
  CollisionContext placing{.carrying = true, .place_stage = true, .padded = false};
  const Eigen::Isometry3d place_face = above(over_face, place_top.z());
  auto place = Straight("place", pre_place, pre_place_face, place_face, placing, strict);
  if (!place.ok()) return place.status();
  place->insert(place->begin(), pre_place);
  const Joints placed = place->back();

  // Blended from the grasp to the placed pose where the sweep is free and the strict parts
  // stay on their lines; else blended down to the split and rest to rest below it; else rest
  // to rest throughout. A regrasp's lift starts strict among the neighbours: rest to rest.
  std::vector<Leg> carry;
  if (regrasp) AddMove(Stage::kLift, std::move(*lift), true);
  else carry.push_back({Stage::kLift, std::move(*lift), carrying_contact, true});
  carry.push_back({Stage::kTransfer, std::move(*transfer), carrying_free, true});
  if (upper->size() > 1) carry.push_back({Stage::kApproach, std::move(*upper), padded_carry, true});
  // The strict lines bind where the carried box's base is below the highest top around the
  // target (beside its neighbours); above it no neighbour is within its reach sideways and
  // the unpadded check at every controller sample decides.
  const double beside_z = world_.BinTopNear(place_top, reach) + h;
  std::vector<Leg> near;  // the strict rest
  if (!lower->empty()) {
    near.push_back({Stage::kApproach, std::move(*lower), carrying_contact, true,
                    Line{lower_from, pre_place_face}, beside_z});
  }
  near.push_back({Stage::kPlace, std::move(*place), placing, true, Line{pre_place_face, place_face},
                  beside_z});
  std::vector<Leg> all = carry;
  all.insert(all.end(), near.begin(), near.end());
  if (!TryChain(all)) {
    AddChain(carry);
    for (const Leg& leg : near) AddMove(leg.stage, leg.knots, leg.carrying);
  }

  // release, then retreat straight up to the transfer height (the next move starts in free
  // space above the stack).
  Add(Dwell(Stage::kRelease, placed, cell_.release_seconds, time_, false));
  if (request_.end_on_release) {
    plan_.end = placed;
    return std::move(plan_);
  }
  CollisionContext released{.target_placed = true, .padded = false};
  // The cup leaves from inside the box's top, clear of its neighbours: loose.
  double up_z = retreat_z;
  if (params_.lower_transfers) {
    // The lowest height from which the way to the conveyor's pre-grasp is a free direct edge
    // (what the next move's pick does first); the next move checks it again.
    CollisionContext next_free{.target_placed = true, .padded = true};
    const Eigen::Vector3d next_top = cell_.pick.translation();
    const double low = place_top.z() + approach;
    constexpr int kTries = 6;
    for (int k = 0; k < kTries; ++k) {
      const double z = low + (retreat_z - low) * k / kTries;
      const auto q = Ik(above(place_face, z), placed);
      if (!q) continue;
      auto next = IkOverBox("retreat", "next pre-grasp", next_top + Eigen::Vector3d(0, 0, approach),
                            Yaw(cell_.pick), *q);
      if (next.ok() && world_.Free(*q, next_free) &&
          !world_.EdgeCollision(*q, next->first, free_step_, next_free)) {
        up_z = z;
        break;
      }
    }
  }
  auto retreat = Straight("retreat", placed, place_face, above(place_face, up_z), released, loose);
  if (!retreat.ok()) return retreat.status();
  retreat->insert(retreat->begin(), placed);
  plan_.end = retreat->back();
  AddChain({{Stage::kRetreat, std::move(*retreat), released, false}});
  return std::move(plan_);
}

class ArmMotionPlanner : public MotionPlanner {
 public:
  explicit ArmMotionPlanner(const ArmMotionParams& params) : params_(params) {
    // OMPL seeds every RNG from one process-wide generator, settable once before the first
    // RNG exists: a process that plans the same moves in the same order repeats its paths.
    static std::once_flag once;
    std::call_once(once, [&] {
      ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
      ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(params.seed));
    });
  }

  Result<MovePlan> PlanMove(const Cell& cell, const Scene& scene,
                            const MoveRequest& request) override {
    if (!WithinLimits(cell.limits, request.start)) {
      return Status::FailedPrecondition("start: the configuration is outside the joint limits");
    }
    MovePlanning planning(params_, cell, scene, request);
    return planning.Run();
  }

  Result<MovePlan> PlanRetreat(const Cell& cell, const Scene& scene, const Joints& start,
                               double start_time) override {
    if (!WithinLimits(cell.limits, start)) {
      return Status::FailedPrecondition("start: the configuration is outside the joint limits");
    }
    MoveRequest request;
    request.box_size = {0.01, 0.01, 0.01};  // nothing is carried; sizes the sweep's step
    request.start = start;
    request.start_time = start_time;
    MovePlanning planning(params_, cell, scene, request);
    return planning.RunRetreat();
  }

 private:
  ArmMotionParams params_;
};

}  // namespace

std::unique_ptr<MotionPlanner> MakeArmMotionPlanner(const ArmMotionParams& params) {
  return std::make_unique<ArmMotionPlanner>(params);
}

}  // namespace jp::exec
