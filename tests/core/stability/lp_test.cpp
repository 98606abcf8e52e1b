#include "core/stability/lp.h"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

namespace jp {
namespace {

// min x + y  s.t.  x + 2y >= 4,  3x + y >= 6,  x, y >= 0: optimum (1.6, 1.2).
TEST(SolveLp, SmallProgramOptimum) {
  LinearProgram lp;
  const int x = lp.AddColumn(0, kLpInfinity, 1);
  const int y = lp.AddColumn(0, kLpInfinity, 1);
  const int r0 = lp.AddRow(4, kLpInfinity);
  const int r1 = lp.AddRow(6, kLpInfinity);
  lp.Set(r0, x, 1);
  lp.Set(r0, y, 2);
  lp.Set(r1, x, 3);
  lp.Set(r1, y, 1);
  const LpResult r = SolveLp(lp);
  ASSERT_TRUE(r.feasible);
  ASSERT_EQ(r.x.size(), 2u);
  EXPECT_NEAR(r.x[0], 1.6, 1e-9);
  EXPECT_NEAR(r.x[1], 1.2, 1e-9);
}

TEST(SolveLp, InfeasibleProgram) {
  LinearProgram lp;
  const int x = lp.AddColumn(0, 1, 0);
  const int r = lp.AddRow(2, kLpInfinity);  // x >= 2 with x <= 1
  lp.Set(r, x, 1);
  EXPECT_FALSE(SolveLp(lp).feasible);
}

TEST(SolveLp, DuplicateEntriesAdd) {
  LinearProgram lp;
  const int x = lp.AddColumn(0, kLpInfinity, 1);
  const int r = lp.AddRow(3, 3);
  lp.Set(r, x, 1);
  lp.Set(r, x, 2);  // 3x = 3
  const LpResult res = SolveLp(lp);
  ASSERT_TRUE(res.feasible);
  EXPECT_NEAR(res.x[0], 1.0, 1e-9);
}

TEST(SolveLp, NoRowsIsFeasible) {
  LinearProgram lp;
  lp.AddColumn(1, 2, 1);
  const LpResult r = SolveLp(lp);
  ASSERT_TRUE(r.feasible);
  EXPECT_EQ(r.x[0], 1.0);
}

// min x + y  s.t.  x + 2y = b0,  3x + y = b1,  x, y >= 0, for b = (4, 6) then (5, 5) then an
// infeasible (-1, 1): each answer as from scratch.
TEST(LpSolver, NewRightHandSidesFromTheLastBasis) {
  LinearProgram lp;
  const int x = lp.AddColumn(0, kLpInfinity, 1);
  const int y = lp.AddColumn(0, kLpInfinity, 1);
  const int r0 = lp.AddRow(4, 4);
  const int r1 = lp.AddRow(6, 6);
  lp.Set(r0, x, 1);
  lp.Set(r0, y, 2);
  lp.Set(r1, x, 3);
  lp.Set(r1, y, 1);
  LpSolver solver(lp);
  LpResult r = solver.Solve();
  ASSERT_TRUE(r.feasible);
  EXPECT_NEAR(r.x[0], 1.6, 1e-9);
  EXPECT_NEAR(r.x[1], 1.2, 1e-9);
  solver.SetRowBounds({5, 5}, {5, 5});  // x + 2y = 5, 3x + y = 5: (1, 2)
  r = solver.Solve();
  ASSERT_TRUE(r.feasible);
  EXPECT_NEAR(r.x[0], 1.0, 1e-9);
  EXPECT_NEAR(r.x[1], 2.0, 1e-9);
  solver.SetRowBounds({-1, 1}, {-1, 1});  // x + 2y = -1 has no solution with x, y >= 0
  EXPECT_FALSE(solver.Solve().feasible);
  solver.SetRowBounds({4, 6}, {4, 6});
  r = solver.Solve();
  ASSERT_TRUE(r.feasible);
  EXPECT_NEAR(r.x[0], 1.6, 1e-9);
}

// A basis is a hint: the optimal one, a partial one or a nonsense one (every column basic, more
// basics than rows) all lead to the same optimum.
TEST(LpSolver, AnyBasisGivesTheSameAnswer) {
  LinearProgram lp;
  for (int c = 0; c < 4; ++c) lp.AddColumn(0, kLpInfinity, 1 + c);
  const int r0 = lp.AddRow(2, 2), r1 = lp.AddRow(3, kLpInfinity);
  for (int c = 0; c < 4; ++c) {
    lp.Set(r0, c, 1);
    lp.Set(r1, c, c);
  }
  // min x0 + 2x1 + 3x2 + 4x3, x0 + x1 + x2 + x3 = 2, x1 + 2x2 + 3x3 >= 3: optimum 5, reached
  // at (0.5, 0, 1.5, 0), (0, 1, 1, 0) and (1, 0, 0, 1), so compare objective values.
  auto cost = [](const LpResult& r) { return r.x[0] + 2 * r.x[1] + 3 * r.x[2] + 4 * r.x[3]; };
  const LpResult cold = SolveLp(lp);
  ASSERT_TRUE(cold.feasible);
  LpSolver first(lp);
  ASSERT_TRUE(first.Solve().feasible);
  std::vector<signed char> columns, rows;
  first.Basis(columns, rows);
  ASSERT_EQ(columns.size(), 4u);
  ASSERT_EQ(rows.size(), 2u);
  const std::vector<std::pair<std::vector<signed char>, std::vector<signed char>>> bases{
      {columns, rows},
      {{columns[0], kLpNoStatus}, {}},
      {std::vector<signed char>(4, 1), std::vector<signed char>(2, 1)}};  // 1: basic (CLP)
  for (const auto& [c, r] : bases) {
    LpSolver solver(lp);
    solver.SetBasis(c, r);
    const LpResult warm = solver.Solve();
    ASSERT_TRUE(warm.feasible);
    EXPECT_NEAR(cost(warm), cost(cold), 1e-9);
  }
}

}  // namespace
}  // namespace jp
