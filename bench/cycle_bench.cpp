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
//       [--rest-to-rest] [--retreat-in-move] [--retreat-extra M] [--accel-scale F]
// --rest-to-rest: no blending (ArmMotionParams::blend off), the arm stops at every knot.
// By default each move ends on its release and the next one starts with the retreat from it
// (MoveRequest::end_on_release, retreat_first), as Execute plans in simulate mode; the last
// box's retreat (PlanRetreat) counts too. --retreat-in-move: every move ends with its own
// retreat, at rest above the stack (as Execute plans in live mode). --retreat-extra M: the
// empty cup's retreat M higher (ArmMotionParams::retreat_extra), a sensitivity figure.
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

#include "bench/cycle_order.h"
#include "executor/cell/reference_cells.h"
#include "executor/motion/arm_motion_planner.h"

using namespace jp;
using namespace jp::exec;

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
    } else if (!std::strcmp(argv[i], "--retreat-extra") && i + 1 < argc) {
      motion.retreat_extra = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--retreat-in-move")) {
      retreat_with_next = false;
    } else if (!std::strcmp(argv[i], "--accel-scale") && i + 1 < argc) {
      accel_scale = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--cartesian-step") && i + 1 < argc) {
      motion.cartesian_step = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: cycle_bench [--height MM] [--cartesian-step M] [--lower-transfers] "
                   "[--rest-to-rest] [--retreat-in-move] [--retreat-extra M] [--accel-scale F]\n");
      return 2;
    }
  }
  auto plan = PlanCyclePallet(height);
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
      "tolerance %.4f / %.3f m, lower_transfers %d, blend %d, retreat with next move %d "
      "(extra %.3f m), accelerations x %.2f\n\n",
      motion.collision_step, motion.padding, motion.cartesian_step, motion.cartesian_tolerance,
      motion.free_tolerance, motion.lower_transfers ? 1 : 0, motion.blend ? 1 : 0,
      retreat_with_next ? 1 : 0, motion.retreat_extra, accel_scale);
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
    for (const SceneBox& box : CycleBoxes(placements)) {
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
        // segment's end when it ends still (the grasp and the placed pose, before the dwells).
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
      "times per box the arm comes to rest, the two before the vacuum dwells included; unblended: "
      "chains kept rest to rest because their blend failed its checks)\n");
  return 0;
}
