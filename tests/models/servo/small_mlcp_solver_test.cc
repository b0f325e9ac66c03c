#include "models/servo/small_mlcp_solver.h"

#include <gtest/gtest.h>

#include <vector>

namespace gearsim::models {
namespace {

struct Lcp {
  btMatrixXu a;
  btVectorXu b, x, lo, hi;
  btAlignedObjectArray<int> dependency;
  explicit Lcp(const std::vector<std::vector<double>>& rows) {
    const int n = static_cast<int>(rows.size());
    a.resize(n, n);
    b.resize(n);
    x.resize(n);
    lo.resize(n);
    hi.resize(n);
    dependency.resize(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) a.setElem(i, j, rows[i][j]);
      x[i] = 0.0;
      dependency[i] = -1;
    }
  }
  bool Solve() { return SmallMlcpSolver().solveMLCP(a, b, x, lo, hi, dependency, 10); }
};

// One bilateral row and one unilateral row, A = [[2, 1], [1, 2]].
// b = (1, 3): the unconstrained solution x = (-1/3, 5/3) has x1 >= 0, so both rows are free.
// b = (1, -3): unconstrained x1 = -7/3 < 0, so row 1 sits at its bound x1 = 0, x0 = b0 / 2,
// and its slack w1 = A x - b = 1/2 + 3 >= 0.
TEST(SmallMlcpSolverTest, SolvesBilateralPlusUnilateralExactly) {
  Lcp lcp({{2, 1}, {1, 2}});
  lcp.lo[0] = -SIMD_INFINITY;
  lcp.hi[0] = SIMD_INFINITY;
  lcp.lo[1] = 0.0;
  lcp.hi[1] = SIMD_INFINITY;
  lcp.b[0] = 1.0;
  lcp.b[1] = 3.0;
  ASSERT_TRUE(lcp.Solve());
  EXPECT_NEAR(lcp.x[0], -1.0 / 3.0, 1e-15);
  EXPECT_NEAR(lcp.x[1], 5.0 / 3.0, 1e-15);
  lcp.b[1] = -3.0;
  ASSERT_TRUE(lcp.Solve());
  EXPECT_NEAR(lcp.x[0], 0.5, 1e-15);
  EXPECT_EQ(lcp.x[1], 0.0);
}

// A box bound: x in [-1, 1] with A = 1, b = 5 clamps at the upper bound (w = 1 - 5 <= 0).
TEST(SmallMlcpSolverTest, ClampsAtAnUpperBound) {
  Lcp lcp(std::vector<std::vector<double>>{{1.0}});
  lcp.lo[0] = -1.0;
  lcp.hi[0] = 1.0;
  lcp.b[0] = 5.0;
  ASSERT_TRUE(lcp.Solve());
  EXPECT_EQ(lcp.x[0], 1.0);
}

// A singular bilateral system has no consistent solution: the solver says so, so Bullet falls
// back (and the plant reports it) instead of using garbage.
TEST(SmallMlcpSolverTest, RefusesASingularSystem) {
  Lcp lcp({{1, 1}, {1, 1}});
  for (int i = 0; i < 2; ++i) {
    lcp.lo[i] = -SIMD_INFINITY;
    lcp.hi[i] = SIMD_INFINITY;
  }
  lcp.b[0] = 1.0;
  lcp.b[1] = 2.0;  // contradicts row 0
  EXPECT_FALSE(lcp.Solve());
}

TEST(SmallMlcpSolverTest, RefusesFrictionStyleDependencies) {
  Lcp lcp(std::vector<std::vector<double>>{{1.0}});
  lcp.lo[0] = 0.0;
  lcp.hi[0] = 1.0;
  lcp.dependency[0] = 0;
  EXPECT_FALSE(lcp.Solve());
}

}  // namespace
}  // namespace gearsim::models
