// The generic BRKGA engine (core/search/brkga.h): determinism for a seed and across thread
// counts, elitism, the work budget, and a tiny problem it solves.
#include "core/search/brkga.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace jp::search {
namespace {

// Sorting as a search: the keys give a permutation of 0..n-1; fitness counts the positions
// holding the wrong value (0 is the identity). The plan is the permutation.
struct Sorting {
  int n;
  Decoded<std::vector<int>> operator()(const RandomKeys& keys) const {
    Decoded<std::vector<int>> out;
    out.plan = OrderOfKeys(keys, n);
    out.fitness = 0;
    for (int k = 0; k < n; ++k) out.fitness += out.plan[k] != k;
    return out;
  }
};

struct Trace {
  std::vector<double> improvements;
  std::vector<double> generation_best;
  BrkgaBest<std::vector<int>> best;
};

Trace Solve(int n, int decodes, std::uint64_t seed, int threads,
            const std::vector<RandomKeys>& seeds = {}) {
  Brkga<std::vector<int>> ga(n, {.population = 40, .seed = seed}, Sorting{n});
  ThreadTeam team(threads);
  Trace trace;
  int taken = 0;
  trace.best = ga.Run(
      seeds, team, threads, [&] { return taken++ < decodes; },
      [&](const BrkgaBest<std::vector<int>>& b) { trace.improvements.push_back(b.fitness); },
      [&](double best) { trace.generation_best.push_back(best); });
  return trace;
}

TEST(Brkga, SolvesATinyPermutationProblem) {
  const Trace t = Solve(6, 4000, 1, 1);
  ASSERT_TRUE(t.best.plan.has_value());
  EXPECT_EQ(t.best.fitness, 0);
  EXPECT_EQ(*t.best.plan, (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

TEST(Brkga, IsDeterministicForASeedAndTheThreadCount) {
  const Trace a = Solve(30, 1500, 7, 1);
  const Trace b = Solve(30, 1500, 7, 1);
  const Trace c = Solve(30, 1500, 7, 3);
  EXPECT_EQ(a.improvements, b.improvements);
  EXPECT_EQ(a.best.keys, b.best.keys);
  EXPECT_EQ(a.improvements, c.improvements);
  EXPECT_EQ(a.best.keys, c.best.keys);
  const Trace other = Solve(30, 1500, 8, 1);
  EXPECT_NE(a.best.keys, other.best.keys);  // the seed matters
}

TEST(Brkga, ImprovementsAreStrictAndTheBestNeverGetsWorse) {
  const Trace t = Solve(40, 3000, 3, 2);
  ASSERT_GE(t.improvements.size(), 2u);
  for (std::size_t k = 1; k < t.improvements.size(); ++k) {
    EXPECT_LT(t.improvements[k], t.improvements[k - 1]);
  }
  EXPECT_EQ(t.best.fitness, t.improvements.back());
  EXPECT_GT(t.best.generations, 10);
}

TEST(Brkga, ElitismKeepsTheBestInThePopulation) {
  // Seeded with the optimum (the identity), every generation's population still holds it: a
  // child or mutant of 25 keys is all but never the identity itself.
  const int n = 25;
  std::vector<int> identity(n);
  for (int k = 0; k < n; ++k) identity[k] = k;
  const Trace seeded = Solve(n, 2000, 5, 2, {KeysOfOrder(identity, n)});
  ASSERT_GT(seeded.generation_best.size(), 20u);
  for (double best : seeded.generation_best) EXPECT_EQ(best, 0);
  EXPECT_EQ(seeded.best.keys, KeysOfOrder(identity, n));
  // Unseeded, the population's best never gets worse from one generation to the next.
  const Trace t = Solve(n, 2000, 5, 2);
  for (std::size_t g = 1; g < t.generation_best.size(); ++g) {
    EXPECT_LE(t.generation_best[g], t.generation_best[g - 1]);
  }
}

TEST(Brkga, StopsExactlyAtTheWorkBudget) {
  // Population 40, elite 4 (kept undecoded): 40 decodes for the first generation, 36 after.
  for (int decodes : {1, 17, 40, 41, 333}) {
    const Trace t = Solve(10, decodes, 2, 2);
    EXPECT_EQ(t.best.decodes, decodes);
    EXPECT_EQ(t.best.generations, decodes < 40 ? 0 : 1 + (decodes - 40) / 36) << decodes;
    EXPECT_EQ(static_cast<int>(t.generation_best.size()), t.best.generations);
  }
}

TEST(Brkga, KeysOfOrderDecodeBackToTheOrder) {
  const std::vector<int> position_of = {3, 0, 2, 1};  // unit 0 at position 3, ...
  const RandomKeys keys = KeysOfOrder(position_of, 6);
  ASSERT_EQ(keys.size(), 6u);
  EXPECT_EQ(OrderOfKeys(keys, 4), (std::vector<int>{1, 3, 2, 0}));
  for (double k : keys) {
    EXPECT_GE(k, 0);
    EXPECT_LT(k, 1);
  }
}

}  // namespace
}  // namespace jp::search
