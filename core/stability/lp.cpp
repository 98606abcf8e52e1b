#include "core/stability/lp.h"

#include <algorithm>
#include <chrono>

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>

namespace jp {

int LinearProgram::AddColumn(double lo, double hi, double cost) {
  col_lo.push_back(lo);
  col_hi.push_back(hi);
  objective.push_back(cost);
  return static_cast<int>(col_lo.size()) - 1;
}

int LinearProgram::AddRow(double lo, double hi) {
  row_lo.push_back(lo);
  row_hi.push_back(hi);
  return static_cast<int>(row_lo.size()) - 1;
}

LpResult SolveLp(const LinearProgram& lp) {
  const auto start = std::chrono::steady_clock::now();
  LpResult out;
  const int cols = static_cast<int>(lp.col_lo.size());
  const int rows = static_cast<int>(lp.row_lo.size());
  if (rows == 0) {
    out.feasible = true;
    for (int c = 0; c < cols; ++c) {
      out.x.push_back(std::clamp(0.0, lp.col_lo[c], lp.col_hi[c]));
    }
    return out;
  }
  std::vector<int> row_index, col_index;
  std::vector<double> values;
  row_index.reserve(lp.entries.size());
  col_index.reserve(lp.entries.size());
  values.reserve(lp.entries.size());
  for (const LinearProgram::Entry& e : lp.entries) {
    row_index.push_back(e.row);
    col_index.push_back(e.col);
    values.push_back(e.value);
  }
  // Triplet form; CoinPackedMatrix sums duplicate entries.
  CoinPackedMatrix matrix(true, row_index.data(), col_index.data(), values.data(),
                          static_cast<CoinBigIndex>(values.size()));
  if (matrix.getNumCols() < cols) matrix.setDimensions(rows, cols);
  if (matrix.getNumRows() < rows) matrix.setDimensions(rows, cols);

  // CLP takes COIN_DBL_MAX as infinity.
  auto finite = [](std::vector<double> v) {
    for (double& x : v) {
      if (x == kLpInfinity) x = COIN_DBL_MAX;
      if (x == -kLpInfinity) x = -COIN_DBL_MAX;
    }
    return v;
  };
  const std::vector<double> col_lo = finite(lp.col_lo), col_hi = finite(lp.col_hi);
  const std::vector<double> row_lo = finite(lp.row_lo), row_hi = finite(lp.row_hi);

  ClpSimplex model;
  model.setLogLevel(0);
  model.loadProblem(matrix, col_lo.data(), col_hi.data(), lp.objective.data(), row_lo.data(),
                    row_hi.data());
  model.dual();
  out.feasible = model.isProvenOptimal();
  if (out.feasible) {
    const double* x = model.primalColumnSolution();
    out.x.assign(x, x + cols);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace jp
