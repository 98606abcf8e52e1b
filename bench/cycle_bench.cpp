// Cycle benchmark (issue 11, "Cycle"): planned picks per hour of the motion planner on each
// reference cell (executor/cell/reference_cells.h: base at the origin, conveyor pick at
// (0, -1.6, 0.9) m, EUR pallet deck top at z 0.15 m centred at (1.5, 0, 0), axis speeds from
// KUKA's data sheets). The plan: a fixed 50-carton mixed order (five SKUs, upright) on a
// 1200 x 800 pallet, stacked at most --height mm, planned by jp::Optimize (Jampack); the boxes
// are then moved one by one in the plan's sequence, the scene growing, with no placement error
// and no FRM (the moves only). Prints placements / total segment time as picks per hour, the
// mean and max cycle per box, the time by stage and the RRT-Connect calls.
//
//   build/bench/cycle_bench [--height MM] [--cartesian-step M] [--lower-transfers]
//       [--rest-to-rest] [--accel-scale F]
// --rest-to-rest: no blending (ArmMotionParams::blend off), the arm stops at every knot.
// By default each move ends on its release and the next one starts with the retreat from it
// (MoveRequest::end_on_release, retreat_first), as Execute plans in simulate mode; the last
// box's retreat (PlanRetreat) counts too. --retreat-in-move: every move ends with its own
// retreat, at rest above the stack (as Execute plans in live mode).
// --accel-scale multiplies the cells' acceleration limits (which the data sheets do not give;
// reference_cells.cpp assumes 0.4 s / 0.25 s ramps to full speed): a sensitivity figure only.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "core/optimize.h"
#include "executor/cell/reference_cells.h"
#include "executor/motion/arm_motion_planner.h"

using namespace jp;
using namespace jp::exec;

namespace {

struct Sku {
  Length x, y, z;
  int quantity;
};
// 50 cartons, 0.74 m^3 (64 % of a 1200 x 800 x 1200 stack).
constexpr Sku kOrder[] = {{400, 300, 250, 8},
                          {300, 200, 200, 16},
                          {400, 200, 150, 12},
                          {300, 300, 240, 6},
                          {200, 150, 120, 8}};

Result<Solution> PlanPallet(Length height) {
  BinType bin;
  bin.size = {1200, 800, height};  // mm as ticks
  bin.kind = BinKind::kPallet;
  InstanceBuilder b;
  b.SetBin(bin);
  int k = 0;
  for (const Sku& s : kOrder) {
    ItemType item;
    item.sku = "C" + std::to_string(k++);
    item.size = {s.x, s.y, s.z};
    item.quantity = s.quantity;
    item.rotation = Rotation::kUpright;
    b.AddItem(item);
  }
  auto instance = std::move(b).Build();
  if (!instance.ok()) return instance.status();
  Params params;
  params.planner = Planner::kJampack;
  return Optimize(*instance, params);
}

}  // namespace

int main(int argc, char** argv) {
  Length height = 1200;
  double accel_scale = 1;
  bool retreat_with_next = true;
  ArmMotionParams motion;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--height") && i + 1 < argc) {
      height = std::atol(argv[++i]);
    } else if (!std::strcmp(argv[i], "--lower-transfers")) {
      motion.lower_transfers = true;
    } else if (!std::strcmp(argv[i], "--rest-to-rest")) {
      motion.blend = false;
    } else if (!std::strcmp(argv[i], "--retreat-in-move")) {
      retreat_with_next = false;
    } else if (!std::strcmp(argv[i], "--accel-scale") && i + 1 < argc) {
      accel_scale = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--cartesian-step") && i + 1 < argc) {
      motion.cartesian_step = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: cycle_bench [--height MM] [--cartesian-step M] [--lower-transfers] "
                   "[--rest-to-rest] [--retreat-in-move] [--accel-scale F]\n");
      return 2;
    }
  }
  auto plan = PlanPallet(height);
  if (!plan.ok()) {
    std::fprintf(stderr, "plan failed: %s\n", plan.status().ToString().c_str());
    return 1;
  }
  std::vector<Placement> placements = plan->bins.at(0).placements;
  std::sort(placements.begin(), placements.end(),
            [](const Placement& a, const Placement& b) { return a.sequence < b.sequence; });
  Length stack = 0;
  for (const Placement& p : placements) stack = std::max(stack, p.position.z + p.size[2]);
  std::printf(
      "plan: %zu pallet(s), %zu cartons on the first (Jampack), stack %lld mm "
      "(limit %lld mm)\n",
      plan->bins.size(), placements.size(), static_cast<long long>(stack),
      static_cast<long long>(height));
  std::printf(
      "motion: collision_step %.3f rad, padding %.3f m, cartesian_step %.3f m, "
      "tolerance %.4f / %.3f m, lower_transfers %d, blend %d, accelerations x %.2f\n\n",
      motion.collision_step, motion.padding, motion.cartesian_step, motion.cartesian_tolerance,
      motion.free_tolerance, motion.lower_transfers ? 1 : 0, motion.blend ? 1 : 0, accel_scale);
  const Stage kStages[] = {Stage::kPick,  Stage::kLift,    Stage::kTransfer, Stage::kApproach,
                           Stage::kPlace, Stage::kRelease, Stage::kRetreat};
  std::printf("%-14s %6s %9s %9s %9s %9s %5s %9s |", "cell", "boxes", "total s", "picks/h",
              "mean s", "max s", "rrt", "plan ms");
  for (Stage s : kStages) std::printf(" %8s", StageName(s));
  std::printf(" %8s %6s %9s\n", "edges", "stops", "unblended");
  for (Cell cell : {KukaKr120R2500Pro(), KukaKr150R3100_2()}) {
    for (double& a : cell.limits.max_accel) a *= accel_scale;
    auto planner = MakeArmMotionPlanner(motion);
    Scene scene;
    scene.bin_size = {1.2, 0.8, static_cast<double>(height) / 1000};
    Joints q = cell.home;
    double t = 0, max_cycle = 0;
    int rrt = 0, done = 0, edges = 0, stops = 0, unblended = 0;
    std::map<Stage, double> by_stage;
    std::string failure;
    const auto wall = std::chrono::steady_clock::now();
    for (const Placement& p : placements) {
      SceneBox box;
      box.size = {p.size[0] / 1000.0, p.size[1] / 1000.0, p.size[2] / 1000.0};
      box.pose = {(p.position.x + p.size[0] / 2.0) / 1000, (p.position.y + p.size[1] / 2.0) / 1000,
                  p.position.z / 1000.0, 0};
      MoveRequest request;
      request.box_size = box.size;
      request.to = box.pose;
      request.start = q;
      request.start_time = t;
      request.retreat_first = retreat_with_next && done > 0;
      request.end_on_release = retreat_with_next;
      auto move = planner->PlanMove(cell, scene, request);
      if (!move.ok()) {
        failure = "box " + std::to_string(done) + ": " + move.status().message();
        break;
      }
      const double end = move->segments.back().start_time + move->segments.back().Duration();
      max_cycle = std::max(max_cycle, end - t);
      for (const Segment& s : move->segments) {
        by_stage[s.stage] += s.Duration();
        if (s.knots.size() > 1) edges += static_cast<int>(s.knots.size()) - 1;
        // Where the arm comes to rest: every knot of a rest-to-rest segment, a blended
        // segment's end when it ends still.
        if (!s.Blended() && s.knots.size() > 1) stops += static_cast<int>(s.knots.size()) - 1;
        if (s.Blended()) {
          bool still = true;
          for (double v : s.points.back().velocity) still = still && v == 0;
          stops += still ? 1 : 0;
        }
      }
      rrt += move->rrt_calls;
      unblended += move->unblended;
      t = end;
      q = move->end;
      scene.placed.push_back(box);
      ++done;
    }
    if (retreat_with_next && done > 0 && failure.empty()) {  // the last box's retreat
      auto retreat = planner->PlanRetreat(cell, scene, q, t);
      if (!retreat.ok()) {
        failure = "final retreat: " + retreat.status().message();
      } else {
        for (const Segment& s : retreat->segments) by_stage[s.stage] += s.Duration();
        if (!retreat->segments.empty()) {
          t = retreat->segments.back().start_time + retreat->segments.back().Duration();
        }
      }
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall).count();
    std::printf("%-14s %6d %9.2f %9.0f %9.3f %9.3f %5d %9.0f |", cell.name.c_str(), done, t,
                t > 0 ? 3600.0 * done / t : 0.0, done ? t / done : 0.0, max_cycle, rrt, ms);
    for (Stage s : kStages) std::printf(" %8.3f", done ? by_stage[s] / done : 0.0);
    std::printf(" %8.1f %6.1f %9d\n", done ? static_cast<double>(edges) / done : 0.0,
                done ? static_cast<double>(stops) / done : 0.0, unblended);
    if (!failure.empty()) std::printf("  stopped: %s\n", failure.c_str());
  }
  std::printf(
      "\n(stage columns: mean seconds per box; edges: knot-to-knot edges per box; stops: "
      "times per box the arm comes to rest outside the dwells; unblended: chains kept rest to "
      "rest because their blend collided)\n");
  return 0;
}
