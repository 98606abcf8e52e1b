// A linear program and its solution by COIN-OR CLP. The one place that knows CLP; the
// equilibrium checks (core/stability/equilibrium.h, core/check/) state their LPs here.
#pragma once

#include <limits>
#include <memory>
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

// One program solved for several right-hand sides: Solve, then SetRowBounds and Solve again
// from the last optimal basis (a changed right-hand side keeps it dual feasible, so the dual
// simplex usually needs a few pivots instead of a solve from scratch). Same answers as SolveLp
// on the program with those row bounds.
inline constexpr signed char kLpNoStatus = -1;

class LpSolver {
 public:
  explicit LpSolver(const LinearProgram& lp);
  ~LpSolver();
  LpSolver(const LpSolver&) = delete;
  LpSolver& operator=(const LpSolver&) = delete;

  // Replaces every row's bounds (one per row, as in LinearProgram).
  void SetRowBounds(const std::vector<double>& row_lo, const std::vector<double>& row_hi);
  LpResult Solve();
  // A basis to start the next Solve from, e.g. a related program's (per column and row a
  // status from basis(); kLpNoStatus: nonbasic at its bound for a column, basic for a row).
  // Only a hint: it changes the pivots, not the answer.
  void SetBasis(const std::vector<signed char>& column_status,
                const std::vector<signed char>& row_status);
  // The last Solve's basis (empty before any).
  void Basis(std::vector<signed char>& column_status, std::vector<signed char>& row_status) const;
  int last_iterations() const { return iterations_; }  // simplex pivots of the last Solve

 private:
  struct Model;
  std::unique_ptr<Model> model_;
  int rows_ = 0, cols_ = 0;
  std::vector<double> col_lo_, col_hi_;  // for a program without rows
  int iterations_ = 0;
};

}  // namespace jp
