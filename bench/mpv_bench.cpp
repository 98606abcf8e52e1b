// Standard-instance benchmark: Jampack vs EP-FFD on the Martello-Pisinger-Vigo classes 1-8,
// n = 50..200 (10 instances each), fixed orientation (the literature setting) and free rotation,
// no support rule. Prints total bins per (class, n) against the sum of the L2 lower bounds and
// the mean time per instance; every plan is verified by the independent checker.
//
//   build/bench/mpv_bench [--mpv DIR] [--min-support F]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench/mpv_instances.h"
#include "core/check/checker.h"
#include "core/optimize.h"

using namespace jp;

namespace {

struct Cell {
  long bins = 0;
  double ms = 0;
};

struct Run {
  Planner planner;
  Rotation rotation;
  const char* name;
};

}  // namespace

int main(int argc, char** argv) {
  std::string dir = JP_SHARED_DIR "/bench/mpv";
  double min_support = 0;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--mpv") && a + 1 < argc) {
      dir = argv[++a];
    } else if (!std::strcmp(argv[a], "--min-support") && a + 1 < argc) {
      min_support = std::atof(argv[++a]);
    } else {
      std::fprintf(stderr, "usage: mpv_bench [--mpv DIR] [--min-support F]\n");
      return 2;
    }
  }
  auto l2 = bench::ReadMpvL2(dir + "/bounds.txt");
  if (l2.empty()) {
    std::fprintf(stderr, "error: cannot read %s/bounds.txt\n", dir.c_str());
    return 2;
  }
  const Run runs[] = {{Planner::kJampack, Rotation::kNone, "JP none"},
                      {Planner::kEpFfd, Rotation::kNone, "EP none"},
                      {Planner::kJampack, Rotation::kAny, "JP any"},
                      {Planner::kEpFfd, Rotation::kAny, "EP any"}};
  constexpr int kRuns = 4;
  long total_l2 = 0, total[kRuns] = {}, n50[kRuns] = {}, n50_l2 = 0;
  long checked = 0, invalid = 0;
  std::vector<std::string> jp_not_better;

  std::printf("min_support %.2f; bins summed over 10 instances; ms = mean time per instance\n",
              min_support);
  std::printf("%5s %4s %5s | %8s %8s %8s %8s | %8s %8s %8s %8s\n", "class", "n", "L2", runs[0].name,
              runs[1].name, runs[2].name, runs[3].name, "ms", "ms", "ms", "ms");
  for (int cls = 1; cls <= 8; ++cls) {
    long cls_bins[kRuns] = {};
    for (int n : {50, 100, 150, 200}) {
      Cell cell[kRuns];
      long sum_l2 = 0;
      for (int i = 1; i <= 10; ++i) {
        sum_l2 += l2[{cls, n, i}];
        const std::string path = dir + "/class" + std::to_string(cls) + "/n" + std::to_string(n) +
                                 "_" + std::to_string(i) + ".txt";
        for (int r = 0; r < kRuns; ++r) {
          std::optional<Instance> in = bench::ReadMpvInstance(path, runs[r].rotation, min_support);
          if (!in) {
            std::fprintf(stderr, "error: cannot read %s\n", path.c_str());
            return 2;
          }
          auto t0 = std::chrono::steady_clock::now();
          Result<Solution> s = Optimize(*in, {.planner = runs[r].planner});
          cell[r].ms +=
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
          if (!s.ok()) {
            std::fprintf(stderr, "error: %s on %s: %s\n", runs[r].name, path.c_str(),
                         s.status().ToString().c_str());
            return 1;
          }
          ++checked;
          CheckReport report = CheckPlan(*in, *s);
          if (!report.ok()) {
            ++invalid;
            std::fprintf(stderr, "INVALID %s %s: %s\n", runs[r].name, path.c_str(),
                         report.violations[0].c_str());
          }
          cell[r].bins += static_cast<long>(s->bins.size());
        }
      }
      std::printf("%5d %4d %5ld | %8ld %8ld %8ld %8ld | %8.2f %8.2f %8.2f %8.2f\n", cls, n, sum_l2,
                  cell[0].bins, cell[1].bins, cell[2].bins, cell[3].bins, cell[0].ms / 10,
                  cell[1].ms / 10, cell[2].ms / 10, cell[3].ms / 10);
      total_l2 += sum_l2;
      for (int r = 0; r < kRuns; ++r) {
        total[r] += cell[r].bins;
        cls_bins[r] += cell[r].bins;
      }
      if (n == 50 && cls != 2 && cls != 3) {
        n50_l2 += sum_l2;
        for (int r = 0; r < kRuns; ++r) n50[r] += cell[r].bins;
      }
    }
    if (cls_bins[0] >= cls_bins[1])
      jp_not_better.push_back("class " + std::to_string(cls) + " (none)");
    if (cls_bins[2] >= cls_bins[3])
      jp_not_better.push_back("class " + std::to_string(cls) + " (any)");
    std::printf(
        "      class %d total | %8ld %8ld %8ld %8ld | Jampack vs EP-FFD: none %+.2f%%, any "
        "%+.2f%%\n",
        cls, cls_bins[0], cls_bins[1], cls_bins[2], cls_bins[3],
        100.0 * (cls_bins[0] - cls_bins[1]) / cls_bins[1],
        100.0 * (cls_bins[2] - cls_bins[3]) / cls_bins[3]);
  }
  std::printf(
      "\nall classes, all n: L2 %ld | %s %ld, %s %ld, %s %ld, %s %ld  (published: BRKGA 9772)\n",
      total_l2, runs[0].name, total[0], runs[1].name, total[1], runs[2].name, total[2],
      runs[3].name, total[3]);
  std::printf(
      "n = 50, classes 1,4-8: L2 %ld | %s %ld, %s %ld, %s %ld, %s %ld  (published: EP-FFD 790, "
      "BRKGA 774)\n",
      n50_l2, runs[0].name, n50[0], runs[1].name, n50[1], runs[2].name, n50[2], runs[3].name,
      n50[3]);
  std::printf("EP-FFD (none) vs published 790: %+.2f%%\n", 100.0 * (n50[1] - 790) / 790.0);
  std::printf("plans checked: %ld, invalid: %ld\n", checked, invalid);
  std::printf("classes where Jampack is not better than EP-FFD: %s\n",
              jp_not_better.empty() ? "none" : "");
  for (const std::string& c : jp_not_better) std::printf("  %s\n", c.c_str());
  return invalid == 0 ? 0 : 1;
}
