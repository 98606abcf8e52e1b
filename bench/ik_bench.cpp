// Accuracy and speed of the executor's inverse kinematics on the two reference cells (issue 11's
// acceptance): N poses per cell made as FK of random joint values within limits; the analytic
// OPW solution (every valid branch checked by FK) and the numeric LM solution from a perturbed
// seed. Usage: ik_bench [poses-per-cell (default 100000)] [seed (default 1)]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "executor/cell/reference_cells.h"
#include "executor/kinematics/numeric_ik.h"
#include "executor/kinematics/opw.h"

namespace {

using jp::exec::Cell;
using jp::exec::IkSolutions;
using jp::exec::Joints;

constexpr double kPi = 3.14159265358979323846;
// rad, uniform per joint: the numeric IK's seed is the true configuration perturbed by this much.
constexpr std::array<double, 2> kSeedPerturbations{0.1, 0.5};
constexpr int kTimingRepeats = 3;

std::string CpuName() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown CPU";
}

double PositionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
double RotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

bool SameAngles(const Joints& a, const Joints& b, double tolerance) {
  for (int i = 0; i < 6; ++i) {
    if (std::abs(std::remainder(a[i] - b[i], 2 * kPi)) > tolerance) return false;
  }
  return true;
}

// The thread's CPU time for f, so that time spent waiting for a core of the shared machine does
// not count (its caches are still shared).
template <typename F>
double SecondsOf(F&& f) {
  const auto now = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
  };
  const double start = now();
  f();
  return now() - start;
}

// Prints the analytic row; returns the numeric rows (their own table).
std::string RunCell(const Cell& cell, int poses, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Joints> joints(poses);
  std::vector<Eigen::Isometry3d> targets(poses);
  for (int n = 0; n < poses; ++n) {
    for (int i = 0; i < 6; ++i) {
      joints[n][i] =
          std::uniform_real_distribution<double>(cell.limits.lower[i], cell.limits.upper[i])(rng);
    }
    targets[n] = jp::exec::ForwardKinematics(cell.kinematics, joints[n]);
  }

  // Analytic: time the solves alone (best and worst of a few passes: the machine is shared),
  // then check every returned branch.
  std::vector<IkSolutions> solutions(poses);
  double best = 1e300, worst = 0;
  for (int repeat = 0; repeat < kTimingRepeats; ++repeat) {
    const double seconds = SecondsOf([&] {
      for (int n = 0; n < poses; ++n) {
        solutions[n] = jp::exec::InverseKinematics(cell.kinematics, targets[n]);
      }
    });
    best = std::min(best, seconds);
    worst = std::max(worst, seconds);
  }
  double max_position = 0, sum_position = 0, max_rotation = 0, sum_rotation = 0;
  long branches = 0, recovered = 0;
  for (int n = 0; n < poses; ++n) {
    bool found = false;
    for (int b = 0; b < 8; ++b) {
      if (!solutions[n].valid[b]) continue;
      const Eigen::Isometry3d reached =
          jp::exec::ForwardKinematics(cell.kinematics, solutions[n].q[b]);
      const double position = PositionError(reached, targets[n]);
      const double rotation = RotationError(reached, targets[n]);
      max_position = std::max(max_position, position);
      max_rotation = std::max(max_rotation, rotation);
      sum_position += position;
      sum_rotation += rotation;
      ++branches;
      found = found || SameAngles(solutions[n].q[b], joints[n], 1e-6);
    }
    recovered += found;
  }
  double nearest_seconds = 1e300;
  long nearest_found = 0;
  for (int repeat = 0; repeat < kTimingRepeats; ++repeat) {
    nearest_found = 0;
    nearest_seconds = std::min(nearest_seconds, SecondsOf([&] {
                                 for (int n = 0; n < poses; ++n) {
                                   nearest_found +=
                                       jp::exec::NearestSolution(cell.kinematics, cell.limits,
                                                                 targets[n], joints[n])
                                           .has_value();
                                 }
                               }));
  }
  std::printf(
      "| %s | %d | %.2f | %.3g | %.3g | %.3g | %.3g | %.4f %% | %.3f (%.3f) |"
      " %.3f |\n",
      cell.name.c_str(), poses, double(branches) / poses, max_position * 1e3,
      sum_position / branches * 1e3, max_rotation, sum_rotation / branches,
      100.0 * recovered / poses, best / poses * 1e6, worst / poses * 1e6,
      nearest_seconds / poses * 1e6);
  if (nearest_found != poses) {
    std::printf("(%s: NearestSolution found a configuration for %ld of %d)\n", cell.name.c_str(),
                nearest_found, poses);
  }

  // Numeric: LM from the true configuration perturbed by up to `perturbation` per joint.
  const jp::exec::ForwardFn fk = [&cell](const Joints& q) {
    return jp::exec::ForwardKinematics(cell.kinematics, q);
  };
  std::string numeric_rows;
  for (double perturbation : kSeedPerturbations) {
    long converged = 0, iterations = 0;
    int max_iterations = 0;
    double n_max_position = 0, n_sum_position = 0, n_max_rotation = 0, n_sum_rotation = 0;
    double failed_max_position = 0;
    const double seconds = SecondsOf([&] {
      for (int n = 0; n < poses; ++n) {
        Joints seed_q = joints[n];
        for (double& v : seed_q) {
          v += std::uniform_real_distribution<double>(-perturbation, perturbation)(rng);
        }
        const jp::exec::NumericIkResult r =
            jp::exec::NumericInverseKinematics(fk, cell.limits, targets[n], seed_q);
        iterations += r.iterations;
        max_iterations = std::max(max_iterations, r.iterations);
        // The error as FK gives it, not as the solver reports it.
        const Eigen::Isometry3d reached = fk(r.q);
        const double position = PositionError(reached, targets[n]);
        const double rotation = RotationError(reached, targets[n]);
        if (r.converged) {
          ++converged;
          n_max_position = std::max(n_max_position, position);
          n_max_rotation = std::max(n_max_rotation, rotation);
          n_sum_position += position;
          n_sum_rotation += rotation;
        } else {
          failed_max_position = std::max(failed_max_position, position);
        }
      }
    });
    char row[512];
    std::snprintf(row, sizeof row,
                  "| %s | +-%.1f | %d | %.4f %% | %.2f | %d | %.3g | %.3g | %.3g | %.3g | %.2f |"
                  " %ld | %.3g |\n",
                  cell.name.c_str(), perturbation, poses, 100.0 * converged / poses,
                  double(iterations) / poses, max_iterations, n_max_position * 1e3,
                  n_sum_position / std::max(1L, converged) * 1e3, n_max_rotation,
                  n_sum_rotation / std::max(1L, converged), seconds / poses * 1e6,
                  poses - converged, failed_max_position * 1e3);
    numeric_rows += row;
  }
  return numeric_rows;
}

}  // namespace

int main(int argc, char** argv) {
  const int poses = argc > 1 ? std::atoi(argv[1]) : 100000;
  const uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  if (poses <= 0) {
    std::fprintf(stderr, "usage: ik_bench [poses-per-cell > 0] [seed]\n");
    return 2;
  }
  std::printf(
      "CPU: %s; %d poses per cell (FK of uniform random joints within limits), seed %llu;"
      " analytic IK (OPW):\n\n",
      CpuName().c_str(), poses, static_cast<unsigned long long>(seed));
  std::printf(
      "| cell | poses | valid branches per pose | max position error (mm) |"
      " mean position error (mm) | max rotation error (rad) | mean rotation error (rad) |"
      " original branch recovered | CPU us per solve, best (worst) of %d | CPU us per"
      " NearestSolution |\n",
      kTimingRepeats);
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::string numeric_rows;
  for (const std::string& name : jp::exec::ReferenceCellNames()) {
    numeric_rows += RunCell(*jp::exec::ReferenceCell(name), poses, seed);
  }
  std::printf(
      "\nNumeric IK (LM) from the true joints + U(-d, d) rad per joint (errors over converged"
      " solves, by FK):\n\n"
      "| cell | d (rad) | poses | converged | iterations mean | iterations max |"
      " max position error (mm) | mean position error (mm) | max rotation error (rad) |"
      " mean rotation error (rad) | CPU us per solve | failures | failures' max position error"
      " (mm) |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n%s",
      numeric_rows.c_str());
  return 0;
}
