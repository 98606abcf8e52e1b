// The heightmap oracle (issue 10, thesis 002 §2-3-4): (1) the thesis's protocol for the offline
// oracle: container 50 x 34 x 16 cm, random sets of N = 2..10 items from picnic_items.csv
// (cuboids, all six orientations), the share of sets packed completely into one bin and the time
// per item, beside Jampack on the same sets; (2) bins on MPV instances (n = 50, classes 1, 4-8,
// yaw 0/90 degrees) against Jampack and L2. Every plan goes through the checker.
//   build/bench/heightmap_bench [--sets K] [--resolution MM] [--csv FILE] [--mpv DIR] [--seed S]
// (--resolution: the picnic part's grid cell; 0, the default, automatic)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/mpv_instances.h"
#include "bench/picnic_items.h"
#include "core/check/checker.h"
#include "core/optimize.h"

namespace jp {
namespace {

using bench::CsvItem;
using bench::ReadPicnic;

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct Outcome {
  bool one_bin;
  double ms;
  bool valid;
};

Outcome Run(const Instance& in, Planner planner, Length resolution = 0) {
  const auto t0 = std::chrono::steady_clock::now();
  Params params{.planner = planner};
  params.heightmap.resolution = resolution;
  Result<Solution> s = Optimize(in, params);
  const double ms = Ms(t0);
  if (!s.ok()) return {false, ms, false};
  return {s->bins.size() == 1 && s->unpacked.empty(), ms, CheckPlan(in, *s).ok()};
}

}  // namespace
}  // namespace jp

int main(int argc, char** argv) {
  using namespace jp;
  int sets = 100;
  Length resolution = 0;
  std::uint64_t seed = 1;
  std::string csv = JP_SHARED_DIR "/data/picnic_items.csv";
  std::string mpv = JP_SHARED_DIR "/bench/mpv";
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--sets") && a + 1 < argc) {
      sets = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--resolution") && a + 1 < argc) {
      resolution = std::atol(argv[++a]);
    } else if (!std::strcmp(argv[a], "--csv") && a + 1 < argc) {
      csv = argv[++a];
    } else if (!std::strcmp(argv[a], "--mpv") && a + 1 < argc) {
      mpv = argv[++a];
    } else if (!std::strcmp(argv[a], "--seed") && a + 1 < argc) {
      seed = std::strtoull(argv[++a], nullptr, 10);
    } else {
      std::fprintf(stderr, "usage: heightmap_bench [--sets K] [--csv FILE] [--mpv DIR]\n");
      return 2;
    }
  }
  const std::vector<CsvItem> catalogue = ReadPicnic(csv);
  if (catalogue.empty()) {
    std::fprintf(stderr, "error: cannot read %s\n", csv.c_str());
    return 2;
  }
  long invalid = 0;
  std::printf(
      "picnic: %zu items, container 500 x 340 x 160 mm, %d sets per N, six orientations,"
      " min_support 0.75\n",
      catalogue.size(), sets);
  std::printf("%3s | %12s %12s %12s | %12s\n", "N", "HM one bin", "HM ms/item", "HM max ms/it",
              "JP one bin");
  std::mt19937_64 rng(seed);
  for (int n = 2; n <= 10; ++n) {
    int hm_one = 0, jp_one = 0;
    double hm_ms = 0, hm_max = 0;
    for (int s = 0; s < sets; ++s) {
      const std::vector<int> pick = bench::ShuffledPicnic(catalogue.size(), rng);
      InstanceBuilder b;
      b.SetBin({{500, 340, 160}});
      for (int k = 0; k < n; ++k) {
        const CsvItem& c = catalogue[pick[k]];
        b.AddItem({c.name + "#" + std::to_string(k), c.size, 1, 0, Rotation::kAny});
      }
      Result<Instance> in = std::move(b).Build();
      if (!in.ok()) {
        std::fprintf(stderr, "error: %s\n", in.status().ToString().c_str());
        return 1;
      }
      const Outcome hm = Run(*in, Planner::kHeightmap, resolution);
      const Outcome jp = Run(*in, Planner::kJampack);
      invalid += !hm.valid + !jp.valid;
      hm_one += hm.one_bin;
      jp_one += jp.one_bin;
      hm_ms += hm.ms / n;
      hm_max = std::max(hm_max, hm.ms / n);
    }
    std::printf("%3d | %11.0f%% %12.2f %12.2f | %11.0f%%\n", n, 100.0 * hm_one / sets, hm_ms / sets,
                hm_max, 100.0 * jp_one / sets);
  }

  auto l2 = bench::ReadMpvL2(mpv + "/bounds.txt");
  std::printf("\nMPV n = 50, yaw 0/90 (upright), min_support 0: bins summed over 10 instances\n");
  std::printf("%5s | %5s %9s %9s | %9s %9s\n", "class", "L2", "heightmap", "jampack", "HM ms",
              "JP ms");
  long sums[3] = {};
  for (int cls : {1, 4, 5, 6, 7, 8}) {
    long bins[2] = {}, sum_l2 = 0;
    double ms[2] = {};
    for (int i = 1; i <= 10; ++i) {
      sum_l2 += l2[{cls, 50, i}];
      const std::string path =
          mpv + "/class" + std::to_string(cls) + "/n50_" + std::to_string(i) + ".txt";
      std::optional<Instance> in = bench::ReadMpvInstance(path, Rotation::kUpright, 0);
      if (!in) {
        std::fprintf(stderr, "error: cannot read %s\n", path.c_str());
        return 2;
      }
      const Planner planners[2] = {Planner::kHeightmap, Planner::kJampack};
      for (int p = 0; p < 2; ++p) {
        const auto t0 = std::chrono::steady_clock::now();
        Result<Solution> s = Optimize(*in, {.planner = planners[p]});
        ms[p] += Ms(t0);
        if (!s.ok() || !CheckPlan(*in, *s).ok()) {
          ++invalid;
          continue;
        }
        bins[p] += static_cast<long>(s->bins.size());
      }
    }
    std::printf("%5d | %5ld %9ld %9ld | %9.1f %9.1f\n", cls, sum_l2, bins[0], bins[1], ms[0] / 10,
                ms[1] / 10);
    sums[0] += sum_l2;
    sums[1] += bins[0];
    sums[2] += bins[1];
  }
  std::printf("  sum | %5ld %9ld %9ld   (mean bins per instance: %.1f %.1f %.1f)\n", sums[0],
              sums[1], sums[2], sums[0] / 10.0, sums[1] / 10.0, sums[2] / 10.0);
  std::printf("plans failing the checker or the planner: %ld\n", invalid);
  return invalid == 0 ? 0 : 1;
}
