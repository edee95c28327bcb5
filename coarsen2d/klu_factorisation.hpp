// LU factorisation of the sparse Jacobian dM/dh by SuiteSparse KLU (block triangular form, then AMD
// ordering of each block, then left-looking LU with partial pivoting). Between merges the Jacobian's
// pattern (which heaps are neighbours) stays the same over many factorisations, and the ordering
// depends on the pattern alone: the symbolic analysis of the last pattern seen on the calling thread
// is kept and reused, which leaves the factors exactly as a fresh analysis would give them.
#pragma once

#include <Eigen/SparseCore>

#include <memory>

namespace nvs::coarsen2d {

class KluFactorisation {
 public:
  // SolverError naming KLU's status if the matrix is singular or KLU runs out of memory.
  explicit KluFactorisation(const Eigen::SparseMatrix<double>& matrix);
  ~KluFactorisation();
  KluFactorisation(const KluFactorisation&) = delete;
  KluFactorisation& operator=(const KluFactorisation&) = delete;

  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;

 private:
  struct Analysis;
  struct Numeric;
  std::shared_ptr<const Analysis> analysis_;
  std::unique_ptr<Numeric> numeric_;
};

}  // namespace nvs::coarsen2d
