#include "models/servo/small_mlcp_solver.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>

namespace gearsim::models {
namespace {

enum class RowState { kFree = 0, kAtLower = 1, kAtUpper = 2 };

// Relative slack when checking bounds and complementarity: round-off of a small dense solve.
constexpr double kTolerance = 1e-9;

// Bullet writes "no bound" as SIMD_INFINITY, which is DBL_MAX (finite) in double builds.
bool IsBound(double limit) { return std::abs(limit) < 1e300; }

// Fixed capacity, so a step allocates nothing.
using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, SmallMlcpSolver::kMaxRows,
                             SmallMlcpSolver::kMaxRows>;
using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, SmallMlcpSolver::kMaxRows, 1>;

struct Problem {
  Matrix a;
  Vector b, lo, hi;
  std::array<int, SmallMlcpSolver::kMaxRows> bounded{};
  int bounded_count = 0;
  double scale_a = 0.0, scale_b = 0.0;
};

// Solves the rows for one assignment `code` (base 3 over the bounded rows); true if consistent.
bool TryAssignment(const Problem& p, int code, Vector& x) {
  const int n = static_cast<int>(p.a.rows());
  std::array<RowState, SmallMlcpSolver::kMaxRows> state{};
  for (int i = 0, c = code; i < p.bounded_count; ++i, c /= 3) {
    const int row = p.bounded[i];
    state[row] = static_cast<RowState>(c % 3);
    if (state[row] == RowState::kAtLower && !IsBound(p.lo[row])) return false;
    if (state[row] == RowState::kAtUpper && !IsBound(p.hi[row])) return false;
  }
  std::array<int, SmallMlcpSolver::kMaxRows> free_rows{};
  int f = 0;
  x.setZero(n);
  for (int i = 0; i < n; ++i) {
    if (state[i] == RowState::kFree) {
      free_rows[f++] = i;
    } else {
      x[i] = state[i] == RowState::kAtLower ? p.lo[i] : p.hi[i];
    }
  }
  if (f > 0) {
    Matrix a_ff(f, f);
    Vector r(f);
    for (int i = 0; i < f; ++i) {
      r[i] = p.b[free_rows[i]] - p.a.row(free_rows[i]).dot(x);  // x is 0 on the free rows
      for (int j = 0; j < f; ++j) a_ff(i, j) = p.a(free_rows[i], free_rows[j]);
    }
    const Vector x_free = a_ff.partialPivLu().solve(r);
    if (!x_free.allFinite()) return false;
    for (int i = 0; i < f; ++i) x[free_rows[i]] = x_free[i];
  }
  const Vector w = p.a * x - p.b;
  const double x_scale = std::max(x.cwiseAbs().maxCoeff(), 1e-300);
  const double x_tol = kTolerance * x_scale;
  const double w_tol = kTolerance * (p.scale_a * x_scale + p.scale_b);
  for (int i = 0; i < n; ++i) {
    switch (state[i]) {
      case RowState::kFree:
        if (x[i] < p.lo[i] - x_tol || x[i] > p.hi[i] + x_tol || std::abs(w[i]) > w_tol)
          return false;
        break;
      case RowState::kAtLower:
        if (w[i] < -w_tol) return false;
        break;
      case RowState::kAtUpper:
        if (w[i] > w_tol) return false;
        break;
    }
  }
  return true;
}

}  // namespace

bool SmallMlcpSolver::solveMLCP(const btMatrixXu& A, const btVectorXu& b, btVectorXu& x,
                                const btVectorXu& lo, const btVectorXu& hi,
                                const btAlignedObjectArray<int>& limitDependency, int, bool) {
  const int n = A.rows();
  if (n == 0) return true;
  if (n > kMaxRows) return false;
  Problem p;
  p.a.resize(n, n);
  p.b.resize(n);
  p.lo.resize(n);
  p.hi.resize(n);
  for (int i = 0; i < n; ++i) {
    if (limitDependency.size() > i && limitDependency[i] >= 0) return false;
    p.b[i] = b[i];
    p.lo[i] = lo[i];
    p.hi[i] = hi[i];
    p.scale_b = std::max(p.scale_b, std::abs(b[i]));
    for (int j = 0; j < n; ++j) {
      p.a(i, j) = A(i, j);
      p.scale_a = std::max(p.scale_a, std::abs(A(i, j)));
    }
    if (IsBound(lo[i]) || IsBound(hi[i])) {
      if (p.bounded_count == kMaxBoundedRows) return false;
      p.bounded[p.bounded_count++] = i;
    }
  }
  int combinations = 1;
  for (int i = 0; i < p.bounded_count; ++i) combinations *= 3;

  Vector solution;
  const bool warm = previous_rows_ == n && previous_code_ < combinations;
  for (int attempt = warm ? -1 : 0; attempt < combinations; ++attempt) {
    const int code = attempt < 0 ? previous_code_ : attempt;
    if (attempt >= 0 && warm && code == previous_code_) continue;
    if (!TryAssignment(p, code, solution)) continue;
    for (int i = 0; i < n; ++i) x[i] = solution[i];
    previous_rows_ = n;
    previous_code_ = code;
    return true;
  }
  return false;
}

}  // namespace gearsim::models
