#pragma once
// An exact solver for the small mixed LCPs of the gear train, plugged into Bullet's
// btMultiBodyMLCPConstraintSolver.
//
// Why our own: Bullet's Gauss-Seidel leaves millimetre-scale penetrations in this chain (a light
// motor gear between the heavy rotor and the load makes it converge slowly); its Dantzig solver
// fails on the degenerate resting contacts (then falls back to Gauss-Seidel), and its Lemke
// solver mistreats infinite bounds. The train has at most four rows, so enumerating active sets
// is exact and cheap.

#include <BulletDynamics/MLCPSolvers/btMLCPSolverInterface.h>

namespace gearsim::models {

/// Solves  w = A x - b,  lo <= x <= hi,  x_i = lo_i => w_i >= 0,  x_i = hi_i => w_i <= 0,
/// lo_i < x_i < hi_i => w_i = 0  (Bullet's convention) by trying every assignment of the bounded
/// rows to {free, at lo, at hi} (unbounded rows are always free) and returning the first that is
/// consistent to a relative tolerance. Returns false (Bullet then falls back to Gauss-Seidel)
/// for more than kMaxBoundedRows bounded rows, for friction-style limit dependencies, or when no
/// assignment is consistent (a singular A). The assignment that solved the previous call is
/// tried first: the contact state rarely changes between steps.
class SmallMlcpSolver final : public btMLCPSolverInterface {
 public:
  static constexpr int kMaxRows = 8;
  static constexpr int kMaxBoundedRows = 6;

  bool solveMLCP(const btMatrixXu& A, const btVectorXu& b, btVectorXu& x, const btVectorXu& lo,
                 const btVectorXu& hi, const btAlignedObjectArray<int>& limitDependency,
                 int numIterations, bool useSparsity = true) override;

 private:
  int previous_rows_ = -1;
  int previous_code_ = 0;
};

}  // namespace gearsim::models
