// A linear program and its solution by COIN-OR CLP. The one place that knows CLP; the
// equilibrium checks (core/stability/equilibrium.h, core/check/) state their LPs here.
#pragma once

#include <limits>
#include <vector>

namespace jp {

inline constexpr double kLpInfinity = std::numeric_limits<double>::infinity();

// minimise objective . x  subject to  row_lo <= A x <= row_hi,  col_lo <= x <= col_hi.
struct LinearProgram {
  struct Entry {
    int row = 0;
    int col = 0;
    double value = 0;
  };
  std::vector<double> col_lo, col_hi, objective;  // one per column
  std::vector<double> row_lo, row_hi;             // one per row
  std::vector<Entry> entries;                     // A's non-zeros, any order; duplicates add

  int AddColumn(double lo, double hi, double cost);  // returns its index
  int AddRow(double lo, double hi);                  // returns its index
  void Set(int row, int col, double value) { entries.push_back({row, col, value}); }
};

struct LpResult {
  bool feasible = false;  // an optimal (hence feasible) solution was found
  std::vector<double> x;  // the solution when feasible
  double seconds = 0;     // wall time of the solve
};

// Dual simplex; deterministic. An empty program (no rows) is feasible with x at col_lo clamped
// to 0 where the bounds allow.
LpResult SolveLp(const LinearProgram& lp);

}  // namespace jp
