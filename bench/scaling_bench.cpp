// Scaling benchmark: random orders of 10^2 .. 10^5 units in a 100^3 bin, edges uniform in 10..50,
// one item line per unit. Prints time, bins, the volume lower bound and peak memory per planner;
// each case runs in its own child process so peak RSS is that case's own. Plans are checked.
//
//   build/bench/scaling_bench [--max-units N] [--rotation any|none] [--min-support F] [--seed S]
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

Instance RandomOrder(long units, Rotation rotation, double min_support, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<Length> edge(10, 50);
  InstanceBuilder b;
  b.SetBin({{100, 100, 100}});
  for (long i = 0; i < units; ++i)
    b.AddItem({"u" + std::to_string(i), {edge(rng), edge(rng), edge(rng)}, 1, 0, rotation});
  b.SetOptions({.min_support = min_support});
  return std::move(b).Build().value();
}

Outcome RunInChild(long units, Planner planner, Rotation rotation, double min_support,
                   unsigned seed) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    Outcome o;
    Instance in = RandomOrder(units, rotation, min_support, seed);
    auto t0 = std::chrono::steady_clock::now();
    const double c0 = CpuMs();
    Result<Solution> s = Optimize(in, {.planner = planner});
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

}  // namespace

int main(int argc, char** argv) {
  long max_units = 100000;
  Rotation rotation = Rotation::kAny;
  double min_support = 0;
  unsigned seed = 1;
  for (int a = 1; a + 1 < argc; a += 2) {
    if (!std::strcmp(argv[a], "--max-units")) max_units = std::atol(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--rotation"))
      rotation = std::strcmp(argv[a + 1], "none") ? Rotation::kAny : Rotation::kNone;
    else if (!std::strcmp(argv[a], "--min-support")) min_support = std::atof(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--seed")) seed = static_cast<unsigned>(std::atol(argv[a + 1]));
    else {
      std::fprintf(stderr,
                   "usage: scaling_bench [--max-units N] [--rotation any|none] [--min-support F] "
                   "[--seed S]\n");
      return 2;
    }
  }
  std::printf("bin 100^3, edges U[10,50], rotation %s, min_support %.2f, seed %u\n",
              rotation == Rotation::kAny ? "any" : "none", min_support, seed);
  std::printf("%8s %-8s %10s %10s %8s %8s %10s %6s\n", "units", "planner", "cpu ms", "wall ms",
              "bins", "LB", "peak MiB", "valid");
  int failures = 0;
  for (long units = 100; units <= max_units; units *= 10) {
    for (Planner p : {Planner::kJampack, Planner::kEpFfd}) {
      Outcome o = RunInChild(units, p, rotation, min_support, seed);
      failures += !(o.ok && o.valid);
      std::printf("%8ld %-8s %10.1f %10.1f %8ld %8ld %10.1f %6s\n", units,
                  p == Planner::kJampack ? "jampack" : "ep-ffd", o.cpu_ms, o.ms, o.bins,
                  o.lower_bound, o.peak_kib / 1024.0, o.ok && o.valid ? "yes" : "NO");
      std::fflush(stdout);
    }
  }
  return failures == 0 ? 0 : 1;
}
