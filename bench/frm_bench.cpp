// The fault recovery module (issue 11; Jampacker paper §VII-C, Fig. 5a-c, §VII-D, Fig. 6):
// Execute with a fast fake motion planner (moves are not what this measures) and the simulated
// cell (the error model of Eq. 1, the sensed pose from a rendered depth image through OpenCV).
//   build/bench/frm_bench [--seeds S] [--objects N] [--fig6-objects M] [--pixel MM]
//                         [--fig6-only] [--level I] [--trace LEVEL FRM SEED]
// (--level: only error level I, 0 = headline, in the order printed)
// Fig. 5 runs the FRM's defaults (filtered offset, retry at target + offset); Fig. 6 also runs
// ablations, the paper's FRM (window-mean offset, negated-error retry) and the run without FRM,
// and the defaults over offset_memory.
// Objects: random cartons of the paper's industry dataset classes (bin 220 x 120 x 80 cm; large,
// medium, small cartons drawn with equal odds), laid out in flat layers with the buffer
// reserved around each (a shelf layout: the bench measures execution, not packing).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/model/instance.h"
#include "core/model/solution.h"
#include "executor/execute.h"

namespace jp::exec {
namespace {

constexpr double kMm = 0.001;
constexpr double kDeg = std::numbers::pi / 180;
const Dims kBin{2200, 1200, 800};  // mm, the paper's client container

// The industry classes by carton size (mm): large, medium, small, each x and y uniform in the
// range, height uniform in [150, 400].
struct CartonClass {
  const char* name;
  Length lo, hi;
};
constexpr CartonClass kClasses[] = {{"large", 350, 600}, {"medium", 250, 450}, {"small", 150, 350}};

std::vector<Dims> Cartons(int n, std::uint64_t seed, int only_class = -1) {
  std::mt19937_64 rng(seed * 7919 + 13);
  std::vector<Dims> out;
  for (int i = 0; i < n; ++i) {
    const int c = only_class >= 0 ? only_class : static_cast<int>(rng() % 3);
    std::uniform_int_distribution<Length> side(kClasses[c].lo, kClasses[c].hi), tall(150, 400);
    out.push_back({side(rng), side(rng), tall(rng)});
  }
  return out;
}

// Rows along x, rows stacked along y, flat layers along z; each carton centred in its cell of
// (1 + buffer) x its size, so buffer x d / 2 is free on every side.
struct Layout {
  Instance instance;
  Solution plan;
};
Layout Lay(const std::vector<Dims>& cartons, double buffer) {
  InstanceBuilder builder;
  builder.SetBin({kBin});
  for (std::size_t i = 0; i < cartons.size(); ++i) {
    ItemType t;
    t.sku = "c" + std::to_string(i);
    t.size = cartons[i];
    t.rotation = Rotation::kNone;
    builder.AddItem(t);
  }
  Result<Instance> instance = std::move(builder).Build();
  if (!instance.ok()) {
    std::fprintf(stderr, "%s\n", instance.status().ToString().c_str());
    std::exit(1);
  }
  Solution plan;
  plan.bins.emplace_back();
  Length x = 0, y = 0, z = 0, row_depth = 0, layer_height = 0;
  int sequence = 0;
  for (std::size_t i = 0; i < cartons.size(); ++i) {
    const Dims& d = cartons[i];
    const Length cell_x = static_cast<Length>(std::ceil(d[0] * (1 + buffer)));
    const Length cell_y = static_cast<Length>(std::ceil(d[1] * (1 + buffer)));
    if (x + cell_x > kBin[0]) {  // next row
      x = 0;
      y += row_depth;
      row_depth = 0;
    }
    if (y + cell_y > kBin[1]) {  // next layer
      x = y = row_depth = 0;
      z += layer_height;
      layer_height = 0;
    }
    if (z + d[2] > kBin[2]) {  // next bin
      plan.bins.emplace_back();
      x = y = z = row_depth = layer_height = 0;
      sequence = 0;
    }
    Placement p;
    p.item = static_cast<int>(i);
    p.position = {x + (cell_x - d[0]) / 2, y + (cell_y - d[1]) / 2, z};
    p.size = d;
    p.sequence = sequence++;
    plan.bins.back().placements.push_back(p);
    x += cell_x;
    row_depth = std::max(row_depth, cell_y);
    layer_height = std::max(layer_height, d[2]);
  }
  return {std::move(instance).value(), std::move(plan)};
}

// One dwell of 4 s per move: the cycle is not what is measured.
class FastMotion : public MotionPlanner {
 public:
  Result<MovePlan> PlanMove(const Cell&, const Scene&, const MoveRequest& r) override {
    MovePlan plan;
    plan.segments.push_back({Stage::kTransfer, r.start_time, {r.start}, {4.0}, {2.0}, true});
    plan.end = r.start;
    return plan;
  }
};

struct Counts {
  double fault_free = 0, fault_safe = 0, faulty = 0;  // states over all attempts
  double rectifications = 0, manual = 0, attempts = 0, buffer_consumed = 0;
};

class CountingSink : public ExecutionSink {
 public:
  Status Emit(const ExecutionEvent& e) override {
    if (trace && e.type == EventType::kFaultScore) {
      std::printf(
          "  step %d attempt %d target (%.1f, %.1f) command (%.1f, %.1f) error (%.1f, %.1f)"
          " mm %.2f deg %s\n",
          e.step, e.attempt, e.target.x * 1000, e.target.y * 1000, e.command.x * 1000,
          e.command.y * 1000, e.assessment.error.x * 1000, e.assessment.error.y * 1000,
          e.assessment.error.yaw / kDeg, PlacementStateName(e.assessment.state));
    }
    if (trace && e.type == EventType::kOffset) {
      std::printf("  offset (%.1f, %.1f, %.1f) mm %.2f deg (%s)\n", e.offset.x * 1000,
                  e.offset.y * 1000, e.offset.z * 1000, e.offset.yaw / kDeg, e.message.c_str());
    }
    if (e.type != EventType::kFaultScore) return Status::Ok();
    switch (e.assessment.state) {
      case PlacementState::kFaultFree: ++counts.fault_free; break;
      case PlacementState::kFaultSafe: ++counts.fault_safe; break;
      case PlacementState::kFaulty: ++counts.faulty; break;
    }
    return Status::Ok();
  }
  Counts counts;
  bool trace = false;
};

struct Level {
  const char* name;
  ErrorModel model;
};

std::vector<Level> Levels() {
  const ErrorModel headline;  // sigma 3 mm, 1.5 deg; bias (4, -2) mm, 0.5 deg; drift 0.05 mm
  ErrorModel no_bias = headline;
  no_bias.bias_x = no_bias.bias_y = no_bias.bias_yaw = no_bias.drift_x = 0;
  ErrorModel double_sigma = headline;
  double_sigma.sigma_x = double_sigma.sigma_y = 0.006;
  double_sigma.sigma_yaw = 3 * kDeg;
  ErrorModel half_sigma = headline;  // the bias dominates
  half_sigma.sigma_x = half_sigma.sigma_y = 0.0015;
  half_sigma.sigma_yaw = 0.75 * kDeg;
  ErrorModel drift_only = no_bias;  // the headline's drift from a zero bias
  drift_only.drift_x = headline.drift_x;
  return {{"headline", headline},
          {"no bias", no_bias},
          {"drift only", drift_only},
          {"2x sigma", double_sigma},
          {"half sigma", half_sigma}};
}

struct RunConfig {
  int objects = 1000;
  int window = 4;
  double buffer = 0.1;
  bool frm = true;
  bool learn_yaw = true;
  bool retry_negated_error = false;
  FrmParams::OffsetEstimate estimate = FrmParams::OffsetEstimate::kFiltered;
  int memory = FrmParams{}.offset_memory;
  int only_class = -1;
  double pixel = 0.001;
  bool trace = false;
};

Counts RunOnce(const Level& level, const RunConfig& config, std::uint64_t seed) {
  const Layout layout = Lay(Cartons(config.objects, seed, config.only_class), config.buffer);
  Cell cell;
  cell.error_model = level.model;
  ExecutionOptions options;
  options.plan_buffer = config.buffer;
  options.frm.buffer = config.buffer;
  options.frm.window = config.window;
  options.frm.learn_yaw = config.learn_yaw;
  options.frm.retry_negated_error = config.retry_negated_error;
  options.frm.offset_estimate = config.estimate;
  options.frm.offset_memory = config.memory;
  options.frm.enabled = config.frm;
  options.seed = seed;
  options.camera.pixel = config.pixel;
  FastMotion motion;
  CountingSink sink;
  sink.trace = config.trace;
  std::unique_ptr<PlacementObserver> observer = MakeSimulatedObserver(cell, options);
  const Result<ExecutionSummary> r =
      Execute(layout.instance, layout.plan, kMm, cell, options, motion, *observer, sink);
  if (!r.ok()) {
    std::fprintf(stderr, "Execute: %s\n", r.status().ToString().c_str());
    std::exit(1);
  }
  Counts c = sink.counts;
  c.rectifications = r->rectifications;
  c.manual = r->manual_interventions;
  c.attempts = r->attempts;
  c.buffer_consumed = r->buffer_consumed;
  return c;
}

struct Stat {
  double mean = 0, sd = 0;
};
template <typename F>
Stat Over(const std::vector<Counts>& runs, F field) {
  Stat s;
  for (const Counts& c : runs) s.mean += field(c);
  s.mean /= runs.size();
  for (const Counts& c : runs) s.sd += (field(c) - s.mean) * (field(c) - s.mean);
  s.sd = runs.size() > 1 ? std::sqrt(s.sd / (runs.size() - 1)) : 0;
  return s;
}

std::vector<Counts> Seeds(const Level& level, const RunConfig& config, int seeds) {
  std::vector<Counts> runs;
  for (int s = 1; s <= seeds; ++s) runs.push_back(RunOnce(level, config, s));
  return runs;
}

void PrintStatesRow(const char* label, const std::vector<Counts>& runs) {
  const auto m = [&](auto f) { return Over(runs, f).mean; };
  std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.2f | %.2f |\n", label,
              m([](const Counts& c) { return c.fault_free; }),
              m([](const Counts& c) { return c.fault_safe; }),
              m([](const Counts& c) { return c.faulty; }),
              m([](const Counts& c) { return c.rectifications; }),
              m([](const Counts& c) { return c.manual; }),
              m([](const Counts& c) { return c.buffer_consumed; }));
}

const char* kStatesHeader =
    "| fault-free | fault-safe | faulty | rectifications | manual | buffer consumed |\n";
const char* kStatesRule = "|---|---|---|---|---|---|---|\n";

}  // namespace
}  // namespace jp::exec

int main(int argc, char** argv) {
  using namespace jp::exec;
  int seeds = 10, objects = 1000, fig6_objects = 50;
  double pixel_mm = 1;
  int trace_level = -1;
  bool trace_frm = true;
  std::uint64_t trace_seed = 1;
  bool fig6_only = false;
  int only_level = -1;
  for (int a = 1; a < argc; ++a) {
    const auto next = [&]() {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", argv[a]);
        std::exit(2);
      }
      return argv[++a];
    };
    if (!std::strcmp(argv[a], "--seeds")) {
      seeds = std::atoi(next());
    } else if (!std::strcmp(argv[a], "--objects")) {
      objects = std::atoi(next());
    } else if (!std::strcmp(argv[a], "--fig6-objects")) {
      fig6_objects = std::atoi(next());
    } else if (!std::strcmp(argv[a], "--pixel")) {
      pixel_mm = std::atof(next());
    } else if (!std::strcmp(argv[a], "--fig6-only")) {
      fig6_only = true;
    } else if (!std::strcmp(argv[a], "--level")) {  // only this error level (0 = headline)
      only_level = std::atoi(next());
    } else if (!std::strcmp(argv[a], "--trace")) {  // LEVEL FRM(0|1) SEED: one Fig. 6 run
      trace_level = std::atoi(next());
      trace_frm = std::atoi(next()) != 0;
      trace_seed = std::strtoull(next(), nullptr, 10);
    } else {
      std::fprintf(stderr,
                   "usage: frm_bench [--seeds S] [--objects N] [--fig6-objects M] [--pixel MM] "
                   "[--fig6-only] [--level I] [--trace LEVEL FRM SEED]\n");
      return 2;
    }
  }
  if (seeds < 1 || objects < 1 || fig6_objects < 1 || !(pixel_mm > 0)) {
    std::fprintf(stderr, "seeds, objects >= 1, pixel > 0\n");
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::printf(
      "FRM benchmark: %d seeds, %d objects (Fig. 5), %d objects (Fig. 6), camera %.1f mm/px"
      ", C_th 0.75, p_fs 0.5, k 3\n\n",
      seeds, objects, fig6_objects, pixel_mm);
  const std::vector<Level> levels = Levels();
  RunConfig base;
  base.objects = objects;
  base.pixel = pixel_mm * 0.001;
  if (trace_level >= 0 && trace_level < static_cast<int>(levels.size())) {
    RunConfig c = base;
    c.objects = fig6_objects;
    c.frm = trace_frm;
    c.trace = true;
    const Counts n = RunOnce(levels[trace_level], c, trace_seed);
    std::printf("rectifications %.0f, manual %.0f\n", n.rectifications, n.manual);
    return 0;
  }

  for (int level_index = 0; level_index < static_cast<int>(levels.size()); ++level_index) {
    if (only_level >= 0 && level_index != only_level) continue;
    const Level& level = levels[level_index];
    std::printf(
        "### %s: sigma (%.1f, %.1f) mm, %.2f deg; bias (%.0f, %.0f) mm, %.1f deg; "
        "drift %.2f mm/placement\n\n",
        level.name, level.model.sigma_x * 1000, level.model.sigma_y * 1000,
        level.model.sigma_yaw / kDeg, level.model.bias_x * 1000, level.model.bias_y * 1000,
        level.model.bias_yaw / kDeg, level.model.drift_x * 1000);

    if (!fig6_only) {
      std::printf(
          "Fig. 5a: states vs window size n (buffer 10 %%, industry mix, means over seeds)"
          "\n\n| n %s%s",
          kStatesHeader, kStatesRule);
      for (const int window : {1, 2, 3, 4, 6, 8}) {
        RunConfig c = base;
        c.window = window;
        PrintStatesRow(std::to_string(window).c_str(), Seeds(level, c, seeds));
      }
      std::printf("\nFig. 5b: states vs buffer (window 4, small cartons)\n\n| buffer %s%s",
                  kStatesHeader, kStatesRule);
      for (const double buffer : {0.02, 0.05, 0.10, 0.15, 0.20, 0.25}) {
        RunConfig c = base;
        c.buffer = buffer;
        c.only_class = 2;
        PrintStatesRow((std::to_string(static_cast<int>(std::lround(buffer * 100))) + " %").c_str(),
                       Seeds(level, c, seeds));
      }
      std::printf("\nFig. 5c: states vs buffer (window 4, industry mix)\n\n| buffer %s%s",
                  kStatesHeader, kStatesRule);
      for (const double buffer : {0.02, 0.05, 0.10, 0.15, 0.20, 0.25}) {
        RunConfig c = base;
        c.buffer = buffer;
        PrintStatesRow((std::to_string(static_cast<int>(std::lround(buffer * 100))) + " %").c_str(),
                       Seeds(level, c, seeds));
      }
      // The same 1000 objects at the defaults' point (n 4, buffer 10 %) with the paper's FRM
      // and without FRM: the long-run comparison Fig. 6's 50 objects are too few for.
      std::printf("\n%d objects, window 4, buffer 10 %%, industry mix: FRM vs none\n\n| FRM %s%s",
                  objects, kStatesHeader, kStatesRule);
      PrintStatesRow("defaults", Seeds(level, base, seeds));
      RunConfig paper = base;
      paper.estimate = FrmParams::OffsetEstimate::kWindowMean;
      paper.retry_negated_error = true;
      PrintStatesRow("the paper's", Seeds(level, paper, seeds));
      RunConfig none = base;
      none.frm = false;
      PrintStatesRow("without", Seeds(level, none, seeds));
    }

    std::printf(
        "\nFig. 6: rectifications for %d objects, with vs without FRM (window 4, buffer "
        "10 %%, industry mix; mean +- sd over seeds)\n\n"
        "| FRM | rectifications | manual | attempts | buffer consumed |\n"
        "|---|---|---|---|---|\n",
        fig6_objects);
    // Our defaults (filtered offset, retry at target + offset, dyaw), ablations, the paper's
    // FRM (window-mean offset, negated-error retry), and none.
    using Estimate = FrmParams::OffsetEstimate;
    struct Variant {
      const char* name;
      bool frm, learn_yaw, negated;
      Estimate estimate;
    };
    const Variant variants[] = {
        {"with (defaults: filtered offset, retry at target + offset, dyaw)", true, true, false,
         Estimate::kFiltered},
        {"with, filtered, no dyaw", true, false, false, Estimate::kFiltered},
        {"with, filtered, negated-error retry", true, true, true, Estimate::kFiltered},
        {"with, window mean, retry at target + offset, dyaw", true, true, false,
         Estimate::kWindowMean},
        {"with, window mean, retry at target + offset, no dyaw", true, false, false,
         Estimate::kWindowMean},
        {"with, the paper's (window mean, negated-error retry, dyaw)", true, true, true,
         Estimate::kWindowMean},
        {"without", false, true, true, Estimate::kFiltered}};
    double without = 0;
    std::vector<double> with;
    for (const Variant& v : variants) {
      RunConfig c = base;
      c.objects = fig6_objects;
      c.frm = v.frm;
      c.learn_yaw = v.learn_yaw;
      c.retry_negated_error = v.negated;
      c.estimate = v.estimate;
      const std::vector<Counts> runs = Seeds(level, c, seeds);
      const Stat r = Over(runs, [](const Counts& x) { return x.rectifications; });
      const Stat m = Over(runs, [](const Counts& x) { return x.manual; });
      const Stat at = Over(runs, [](const Counts& x) { return x.attempts; });
      const Stat bc = Over(runs, [](const Counts& x) { return x.buffer_consumed; });
      (v.frm ? with.push_back(r.mean) : void(without = r.mean));
      std::printf("| %s | %.1f +- %.1f | %.2f +- %.2f | %.1f | %.2f |\n", v.name, r.mean, r.sd,
                  m.mean, m.sd, at.mean, bc.mean);
    }
    std::printf("\nrectifications without / with FRM, per variant above:");
    for (const double w : with) std::printf(" %.2fx", w > 0 ? without / w : INFINITY);
    // The defaults' one free constant: how many attempts the filtered estimate remembers.
    std::printf("\n\nFig. 6 defaults vs offset_memory: | memory | rectifications | manual |\n");
    for (const int memory : {4, 10, 20, 50}) {
      RunConfig c = base;
      c.objects = fig6_objects;
      c.memory = memory;
      const std::vector<Counts> runs = Seeds(level, c, seeds);
      std::printf("| %d | %.1f +- %.1f | %.2f |\n", memory,
                  Over(runs, [](const Counts& x) { return x.rectifications; }).mean,
                  Over(runs, [](const Counts& x) { return x.rectifications; }).sd,
                  Over(runs, [](const Counts& x) { return x.manual; }).mean);
    }
    std::printf("\n");
  }
  std::printf("total %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}
