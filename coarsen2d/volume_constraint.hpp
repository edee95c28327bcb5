// Heights from the heaps' material (SPEC.md section 5): between merges each heap keeps its material
// M_i (the part of its cone above the floor, cell_integrals.hpp), so for given apex positions the
// heights solve the N equations M_i(x, y, h) = M_i^0. Newton's method on them uses the sparse
// Jacobian dM_i/dh_j (neighbours only; column sums are the areas above the floor, so it is well posed
// while every heap has a cell), factorised by Eigen's SparseLU. Cost per iteration O(N log N) for the
// cells plus the sparse factorisation.
#pragma once

#include "coarsen2d/cell_integrals.hpp"

#include <vector>

namespace nvs::coarsen2d {

struct HeightSolve {
  std::vector<CellIntegrals> cells;  // at the solved heights
  int iterations = 0;
};

struct HeightSolveOptions {
  double rel_tol = 1e-10;   // on every |M_i - M_i^0| / M_i^0 (or the rounding floor, ~1e-10 near a merge)
  int max_iterations = 30;
};

// Solves in place: cones' h on entry is the starting guess, on return the solution. SolverError
// naming the heap and the residual when Newton does not converge, or when a heap's cell vanishes
// (its cone hidden: its material cannot be held).
HeightSolve solve_heights(std::vector<Cone>& cones, const std::vector<double>& materials, const ConeModel& model,
                          const CellOptions& cell_options, const HeightSolveOptions& options = {});

}  // namespace nvs::coarsen2d
