#include "models/small_mlcp_solver.h"

#include <Eigen/Dense>

#include <cmath>
#include <vector>

namespace gearsim::models {
namespace {

enum class RowState { kFree = 0, kAtLower = 1, kAtUpper = 2 };

// Relative slack when checking bounds and complementarity: round-off of a 4x4 solve.
constexpr double kTolerance = 1e-9;

}  // namespace

bool SmallMlcpSolver::solveMLCP(const btMatrixXu& A, const btVectorXu& b, btVectorXu& x,
                                const btVectorXu& lo, const btVectorXu& hi,
                                const btAlignedObjectArray<int>& limitDependency, int, bool) {
  const int n = A.rows();
  if (n == 0) return true;
  std::vector<int> bounded;
  for (int i = 0; i < n; ++i) {
    if (limitDependency.size() > i && limitDependency[i] >= 0) return false;
    if (std::isfinite(lo[i]) || std::isfinite(hi[i])) bounded.push_back(i);
  }
  if (static_cast<int>(bounded.size()) > kMaxBoundedRows) return false;

  Eigen::MatrixXd a(n, n);
  Eigen::VectorXd rhs(n);
  double scale_a = 0.0, scale_b = 0.0;
  for (int i = 0; i < n; ++i) {
    rhs[i] = b[i];
    scale_b = std::max(scale_b, std::abs(b[i]));
    for (int j = 0; j < n; ++j) {
      a(i, j) = A(i, j);
      scale_a = std::max(scale_a, std::abs(A(i, j)));
    }
  }

  std::vector<RowState> state(n, RowState::kFree);
  const int k = static_cast<int>(bounded.size());
  int combinations = 1;
  for (int i = 0; i < k; ++i) combinations *= 3;
  Eigen::VectorXd solution(n);
  for (int code = 0; code < combinations; ++code) {
    // Decode the assignment; skip states at an infinite bound.
    bool usable = true;
    for (int i = 0, c = code; i < k; ++i, c /= 3) {
      const int row = bounded[i];
      state[row] = static_cast<RowState>(c % 3);
      if (state[row] == RowState::kAtLower && !std::isfinite(lo[row])) usable = false;
      if (state[row] == RowState::kAtUpper && !std::isfinite(hi[row])) usable = false;
    }
    if (!usable) continue;

    std::vector<int> free_rows;
    solution.setZero();
    for (int i = 0; i < n; ++i) {
      if (state[i] == RowState::kFree) {
        free_rows.push_back(i);
      } else {
        solution[i] = state[i] == RowState::kAtLower ? lo[i] : hi[i];
      }
    }
    const int f = static_cast<int>(free_rows.size());
    if (f > 0) {
      Eigen::MatrixXd a_ff(f, f);
      Eigen::VectorXd r(f);
      for (int p = 0; p < f; ++p) {
        r[p] = rhs[free_rows[p]];
        for (int q = 0; q < n; ++q) {
          if (state[q] != RowState::kFree) r[p] -= a(free_rows[p], q) * solution[q];
        }
        for (int q = 0; q < f; ++q) a_ff(p, q) = a(free_rows[p], free_rows[q]);
      }
      const Eigen::VectorXd x_free = a_ff.partialPivLu().solve(r);
      if (!x_free.allFinite()) continue;
      for (int p = 0; p < f; ++p) solution[free_rows[p]] = x_free[p];
    }

    const Eigen::VectorXd w = a * solution - rhs;
    const double x_scale = std::max(solution.cwiseAbs().maxCoeff(), 1e-300);
    const double w_tol = kTolerance * (scale_a * x_scale + scale_b);
    bool consistent = true;
    for (int i = 0; i < n && consistent; ++i) {
      const double x_tol = kTolerance * x_scale;
      switch (state[i]) {
        case RowState::kFree:
          consistent = solution[i] >= lo[i] - x_tol && solution[i] <= hi[i] + x_tol &&
                       std::abs(w[i]) <= w_tol;
          break;
        case RowState::kAtLower:
          consistent = w[i] >= -w_tol;
          break;
        case RowState::kAtUpper:
          consistent = w[i] <= w_tol;
          break;
      }
    }
    if (!consistent) continue;
    for (int i = 0; i < n; ++i) x[i] = solution[i];
    return true;
  }
  return false;
}

}  // namespace gearsim::models
