// Scaling benchmark: random orders of 10^2 .. 10^5 units in a 100^3 bin, edges uniform in 10..50,
// one item line per unit (--per-line Q: Q units per line). Prints time, bins, the volume lower
// bound and peak memory per planner; each case runs in its own child process so peak RSS is that
// case's own. Plans are checked.
// --at-defaults: issue 13's cases instead, Jampack's single pass (search_orders 0) on 10^4 lines x
// 10 units and on kMaxUnits units (2 x 10^4 lines x 10) at min_support 0, 0.75 (the default) and
// 1.0, and EP-FFD (the yardstick) on 10^3 lines x 10 units at each.
//
// --units N: that size alone.
//
//   build/bench/scaling_bench [--max-units N | --units N] [--per-line Q] [--planner jampack|ep-ffd]
//                             [--rotation any|none] [--min-support F] [--seed S] [--at-defaults]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "core/check/checker.h"
#include "core/optimize.h"

using namespace jp;

namespace {

struct Outcome {
  double ms = 0;      // wall clock
  double cpu_ms = 0;  // this process's CPU time: robust on a shared, noisy machine
  long bins = 0;
  long lower_bound = 0;
  long peak_kib = 0;
  int valid = 0;
  int ok = 0;
};

double CpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

struct Case {
  long units = 0;
  long per_line = 1;  // units of each item line
  Planner planner = Planner::kJampack;
  Rotation rotation = Rotation::kAny;
  double min_support = 0;
  unsigned seed = 1;
  int search_orders = -1;  // Jampack's; -1 automatic
};

Instance RandomOrder(const Case& c) {
  std::mt19937_64 rng(c.seed);
  std::uniform_int_distribution<Length> edge(10, 50);
  InstanceBuilder b;
  b.SetBin({{100, 100, 100}});
  for (long i = 0; i < c.units / c.per_line; ++i)
    b.AddItem(
        {"u" + std::to_string(i), {edge(rng), edge(rng), edge(rng)}, c.per_line, 0, c.rotation});
  b.SetOptions({.min_support = c.min_support});
  return std::move(b).Build().value();
}

Outcome RunInChild(const Case& c) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    Outcome o;
    Instance in = RandomOrder(c);
    auto t0 = std::chrono::steady_clock::now();
    const double c0 = CpuMs();
    Params params;
    params.planner = c.planner;
    params.jampack.search_orders = c.search_orders;
    Result<Solution> s = Optimize(in, params);
    o.cpu_ms = CpuMs() - c0;
    o.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (s.ok()) {
      o.ok = 1;
      o.bins = static_cast<long>(s->bins.size());
      o.lower_bound = s->volume_lower_bound;
      o.valid = CheckPlan(in, *s).ok();
    }
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    o.peak_kib = ru.ru_maxrss;
    if (write(fd[1], &o, sizeof o) != static_cast<ssize_t>(sizeof o)) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  Outcome o;
  if (read(fd[0], &o, sizeof o) != static_cast<ssize_t>(sizeof o)) o = {};
  close(fd[0]);
  waitpid(pid, nullptr, 0);
  return o;
}

// One row of the table; returns 1 if the plan failed or was invalid.
int PrintRow(const Case& c) {
  const Outcome o = RunInChild(c);
  std::printf("%8ld %8ld %-8s %8.2f %10.1f %10.1f %8ld %8ld %10.1f %6s\n", c.units, c.per_line,
              c.planner == Planner::kJampack ? "jampack" : "ep-ffd", c.min_support, o.cpu_ms, o.ms,
              o.bins, o.lower_bound, o.peak_kib / 1024.0, o.ok && o.valid ? "yes" : "NO");
  std::fflush(stdout);
  return !(o.ok && o.valid);
}

}  // namespace

int main(int argc, char** argv) {
  long max_units = 100000;
  long min_units = 100;
  Case base;
  bool at_defaults = false;
  int only = -1;  // --planner: one planner's rows alone
  for (int a = 1; a < argc; ++a) {
    const bool has_value = a + 1 < argc;
    if (!std::strcmp(argv[a], "--at-defaults")) at_defaults = true;
    else if (has_value && !std::strcmp(argv[a], "--max-units")) max_units = std::atol(argv[++a]);
    else if (has_value && !std::strcmp(argv[a], "--units"))
      min_units = max_units = std::atol(argv[++a]);
    else if (has_value && !std::strcmp(argv[a], "--per-line"))
      base.per_line = std::max(1L, std::atol(argv[++a]));
    else if (has_value && !std::strcmp(argv[a], "--planner"))
      only =
          static_cast<int>(std::strcmp(argv[++a], "jampack") ? Planner::kEpFfd : Planner::kJampack);
    else if (has_value && !std::strcmp(argv[a], "--rotation"))
      base.rotation = std::strcmp(argv[++a], "none") ? Rotation::kAny : Rotation::kNone;
    else if (has_value && !std::strcmp(argv[a], "--min-support"))
      base.min_support = std::atof(argv[++a]);
    else if (has_value && !std::strcmp(argv[a], "--seed"))
      base.seed = static_cast<unsigned>(std::atol(argv[++a]));
    else {
      std::fprintf(stderr,
                   "usage: scaling_bench [--max-units N | --units N] [--per-line Q] [--planner "
                   "jampack|ep-ffd] "
                   "[--rotation any|none] [--min-support F] [--seed S] [--at-defaults]\n");
      return 2;
    }
  }
  std::printf("bin 100^3, edges U[10,50], rotation %s, seed %u\n",
              base.rotation == Rotation::kAny ? "any" : "none", base.seed);
  std::printf("%8s %8s %-8s %8s %10s %10s %8s %8s %10s %6s\n", "units", "per line", "planner",
              "support", "cpu ms", "wall ms", "bins", "LB", "peak MiB", "valid");
  int failures = 0;
  if (at_defaults) {
    for (double support : {0.0, 0.75, 1.0}) {
      for (long units : {100'000L, static_cast<long>(kMaxUnits)}) {
        Case c = base;
        c.units = units;
        c.per_line = 10;
        c.min_support = support;
        c.search_orders = 0;
        failures += PrintRow(c);
      }
      Case yardstick = base;
      yardstick.units = 10'000;
      yardstick.per_line = 10;
      yardstick.planner = Planner::kEpFfd;
      yardstick.min_support = support;
      failures += PrintRow(yardstick);
    }
    return failures == 0 ? 0 : 1;
  }
  for (long units = min_units; units <= max_units; units *= 10) {
    for (Planner p : {Planner::kJampack, Planner::kEpFfd}) {
      if (only >= 0 && static_cast<int>(p) != only) continue;
      Case c = base;
      c.units = units;
      c.planner = p;
      failures += PrintRow(c);
    }
  }
  return failures == 0 ? 0 : 1;
}
