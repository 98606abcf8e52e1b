// Container-loading benchmark (issue 13): instances in the style of Bischoff & Ratcliff's
// BR1-BR7 (container 587 x 233 x 220 cm; 3, 5, 8, 10, 12, 15, 20 box types), loaded with
// options.objective max_volume. Prints the mean, min and max volume fill per class and the mean
// CPU and wall time per instance; every plan is checked (CheckPlan).
//
//   build/bench/container_bench [--instances N] [--seconds S] [--threads T] [--min-support F]
//                               [--candidates C] [--planner jampack|ep-ffd] [--seed S]
//                               [--classes 1,2,...]
//
// The generator follows Bischoff & Ratcliff's rules as far as docs/benchmarks.md states them:
// edges uniform in [30, 120] (length), [25, 100] (width), [20, 80] (height) cm; each edge may
// stand vertical with probability 1/2 (at least one: the height if none was drawn); boxes of
// uniformly drawn types are added until the cargo's volume exceeds the container's.
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/check/checker.h"
#include "core/optimize.h"

using namespace jp;

namespace {

constexpr Dims kContainer{587, 233, 220};
constexpr int kTypesPerClass[7] = {3, 5, 8, 10, 12, 15, 20};

double CpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

Instance BrInstance(int types, double min_support, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&](Length lo, Length hi) {
    return std::uniform_int_distribution<Length>(lo, hi)(rng);
  };
  std::vector<ItemType> items(types);
  for (int t = 0; t < types; ++t) {
    ItemType& it = items[t];
    it.sku = "T";  // appended: "T" + to_string trips GCC 12's -Wrestrict false positive
    it.sku += std::to_string(t + 1);
    it.size = {uniform(30, 120), uniform(25, 100), uniform(20, 80)};
    it.quantity = 0;
    it.allowed_vertical = 0;
    for (int a = 0; a < 3; ++a) {
      if (rng() % 2) it.allowed_vertical = static_cast<VerticalAxes>(it.allowed_vertical | 1u << a);
    }
    if (it.allowed_vertical == 0) it.allowed_vertical = 0b100;
  }
  const Volume container = VolumeOf(kContainer);
  Volume cargo = 0;
  while (cargo <= container) {
    ItemType& it = items[rng() % types];
    ++it.quantity;
    cargo += VolumeOf(it.size);
  }
  InstanceBuilder b;
  BinType bin;
  bin.size = kContainer;
  b.SetBin(bin);
  for (ItemType& it : items) {
    if (it.quantity > 0) b.AddItem(std::move(it));
  }
  PackingOptions options;
  options.min_support = min_support;
  b.SetOptions(options);
  return std::move(b).Build().value();
}

std::vector<int> ParseClasses(const char* text) {
  std::vector<int> out;
  for (const char* p = text; *p;) {
    out.push_back(std::atoi(p));
    while (*p && *p != ',') ++p;
    if (*p == ',') ++p;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int instances = 100, threads = 1;
  double seconds = 10, min_support = 0;
  std::int64_t candidates = 0;
  std::uint64_t seed = 1;
  Planner planner = Planner::kJampack;
  std::vector<int> classes = {1, 2, 3, 4, 5, 6, 7};
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string flag = argv[a];
    if (flag == "--instances") instances = std::atoi(argv[a + 1]);
    else if (flag == "--seconds") seconds = std::atof(argv[a + 1]);
    else if (flag == "--threads") threads = std::atoi(argv[a + 1]);
    else if (flag == "--min-support") min_support = std::atof(argv[a + 1]);
    else if (flag == "--candidates") candidates = std::atoll(argv[a + 1]);
    else if (flag == "--seed") seed = std::strtoull(argv[a + 1], nullptr, 10);
    else if (flag == "--planner")
      planner = std::strcmp(argv[a + 1], "ep-ffd") ? Planner::kJampack : Planner::kEpFfd;
    else if (flag == "--classes") classes = ParseClasses(argv[a + 1]);
    else {
      std::fprintf(stderr, "unknown flag %s\n", argv[a]);
      return 2;
    }
  }
  std::printf(
      "container_bench: %d instances per class, %.1f s, %d thread(s), min_support %.2f, "
      "candidates %lld, %s, seed %llu\n",
      instances, seconds, threads, min_support, static_cast<long long>(candidates),
      planner == Planner::kEpFfd ? "ep-ffd" : "jampack", static_cast<unsigned long long>(seed));
  std::printf("%-5s %5s %6s %9s %7s %7s %8s %8s %7s\n", "class", "types", "boxes", "mean fill",
              "min", "max", "cpu s", "wall s", "invalid");
  double all_fill = 0;
  int all_count = 0;
  for (int c : classes) {
    if (c < 1 || c > 7) continue;
    double fill_sum = 0, fill_min = 1, fill_max = 0, cpu = 0, wall = 0;
    long boxes = 0;
    int invalid = 0;
    for (int k = 0; k < instances; ++k) {
      const Instance in =
          BrInstance(kTypesPerClass[c - 1], min_support, seed * 1'000'000 + c * 1000 + k);
      boxes += in.total_units();
      Params p;
      p.planner = planner;
      p.objective = Objective::kMaxVolume;
      p.threads = threads;
      p.max_candidates = candidates;
      p.time_budget = std::chrono::milliseconds(static_cast<long long>(seconds * 1000));
      const double cpu0 = CpuMs();
      const auto t0 = std::chrono::steady_clock::now();
      Result<Solution> s = Optimize(in, p);
      wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      cpu += (CpuMs() - cpu0) / 1e3;
      if (!s.ok() || !CheckPlan(in, *s).ok() || s->bins.size() > 1) {
        ++invalid;
        continue;
      }
      const double fill = s->bins.empty() ? 0
                                          : static_cast<double>(PackedVolume(s->bins[0])) /
                                                static_cast<double>(VolumeOf(kContainer));
      fill_sum += fill;
      fill_min = std::min(fill_min, fill);
      fill_max = std::max(fill_max, fill);
    }
    const int valid = instances - invalid;
    all_fill += fill_sum;
    all_count += valid;
    std::printf("BR%-3d %5d %6.1f %8.2f%% %6.2f%% %6.2f%% %8.2f %8.2f %7d\n", c,
                kTypesPerClass[c - 1], static_cast<double>(boxes) / instances,
                valid ? 100 * fill_sum / valid : 0.0, 100 * fill_min, 100 * fill_max,
                cpu / instances, wall / instances, invalid);
    std::fflush(stdout);
  }
  std::printf("all   mean fill %.2f%% over %d instances\n",
              all_count ? 100 * all_fill / all_count : 0.0, all_count);
  return 0;
}
