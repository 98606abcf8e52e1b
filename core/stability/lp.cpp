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

namespace {

// CLP takes COIN_DBL_MAX as infinity.
std::vector<double> Finite(std::vector<double> v) {
  for (double& x : v) {
    if (x == kLpInfinity) x = COIN_DBL_MAX;
    if (x == -kLpInfinity) x = -COIN_DBL_MAX;
  }
  return v;
}

}  // namespace

struct LpSolver::Model {
  ClpSimplex simplex;
};

LpSolver::LpSolver(const LinearProgram& lp)
    : model_(std::make_unique<Model>()),
      rows_(static_cast<int>(lp.row_lo.size())),
      cols_(static_cast<int>(lp.col_lo.size())),
      col_lo_(lp.col_lo),
      col_hi_(lp.col_hi) {
  if (rows_ == 0) return;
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
  if (matrix.getNumCols() < cols_) matrix.setDimensions(rows_, cols_);
  if (matrix.getNumRows() < rows_) matrix.setDimensions(rows_, cols_);
  const std::vector<double> col_lo = Finite(lp.col_lo), col_hi = Finite(lp.col_hi);
  const std::vector<double> row_lo = Finite(lp.row_lo), row_hi = Finite(lp.row_hi);
  ClpSimplex& model = model_->simplex;
  model.setLogLevel(0);
  model.loadProblem(matrix, col_lo.data(), col_hi.data(), lp.objective.data(), row_lo.data(),
                    row_hi.data());
}

LpSolver::~LpSolver() = default;

void LpSolver::SetRowBounds(const std::vector<double>& row_lo, const std::vector<double>& row_hi) {
  ClpSimplex& model = model_->simplex;
  for (int r = 0; r < rows_; ++r) {
    model.setRowBounds(r, row_lo[r] == -kLpInfinity ? -COIN_DBL_MAX : row_lo[r],
                       row_hi[r] == kLpInfinity ? COIN_DBL_MAX : row_hi[r]);
  }
}

void LpSolver::SetBasis(const std::vector<signed char>& column_status,
                        const std::vector<signed char>& row_status) {
  if (rows_ == 0) return;
  ClpSimplex& model = model_->simplex;
  model.createStatus();  // all slack: rows basic, columns at a bound
  for (int c = 0; c < cols_ && c < static_cast<int>(column_status.size()); ++c) {
    if (column_status[c] >= 0) {
      model.setColumnStatus(c, static_cast<ClpSimplex::Status>(column_status[c]));
    }
  }
  for (int r = 0; r < rows_ && r < static_cast<int>(row_status.size()); ++r) {
    if (row_status[r] >= 0) model.setRowStatus(r, static_cast<ClpSimplex::Status>(row_status[r]));
  }
}

void LpSolver::Basis(std::vector<signed char>& column_status,
                     std::vector<signed char>& row_status) const {
  column_status.assign(cols_, kLpNoStatus);
  row_status.assign(rows_, kLpNoStatus);
  if (rows_ == 0) return;
  const ClpSimplex& model = model_->simplex;
  if (model.statusArray() == nullptr) return;
  for (int c = 0; c < cols_; ++c)
    column_status[c] = static_cast<signed char>(model.getColumnStatus(c));
  for (int r = 0; r < rows_; ++r) row_status[r] = static_cast<signed char>(model.getRowStatus(r));
}

LpResult LpSolver::Solve() {
  const auto start = std::chrono::steady_clock::now();
  LpResult out;
  iterations_ = 0;
  if (rows_ == 0) {
    out.feasible = true;
    for (int c = 0; c < cols_; ++c) out.x.push_back(std::clamp(0.0, col_lo_[c], col_hi_[c]));
    return out;
  }
  ClpSimplex& model = model_->simplex;
  // After the first solve the model keeps its basis (status arrays): dual() starts from it.
  model.dual();
  iterations_ = model.numberIterations();
  out.feasible = model.isProvenOptimal();
  if (out.feasible) {
    const double* x = model.primalColumnSolution();
    out.x.assign(x, x + cols_);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

LpResult SolveLp(const LinearProgram& lp) {
  const auto start = std::chrono::steady_clock::now();
  LpSolver solver(lp);
  LpResult out = solver.Solve();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace jp
