#include "core/stability/lp.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace jp
