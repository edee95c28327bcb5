// Heights from the heaps' material (docs/design.md section 5.3): between merges each heap keeps its
// material M_i (the part of its cone above the floor, cell_integrals.hpp), so for given apex
// positions the heights solve the N equations M_i(x, y, h) = M_i^0. Newton's method on them uses the
// sparse Jacobian dM_i/dh_j (neighbours only; column sums are the areas above the floor, so it is
// well posed while every heap has a cell), factorised by SuiteSparse KLU (klu_factorisation.hpp). The
// first evaluation costs O(N log N) for the cells; each Newton step then recomputes only the cells
// around the heaps it moves (updated_cells), plus the sparse factorisation.
//
// The same constraint differentiated in time (index reduction) gives the heights' rates from the
// apexes' velocities: sum_j dM_i/dh_j dh_j/dt = -sum_k dM_i/dc_k . dc_k/dt, and linearised at a
// nearby state it gives the Newton correction of the heights; both from one sparse factorisation
// (ConstraintLinearisation), used by the index-reduced dynamics of cone_dynamics.hpp.
#pragma once

#include "coarsen2d/cell_integrals.hpp"

#include <memory>
#include <vector>

namespace nvs::coarsen2d {

class KluFactorisation;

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
// (its cone hidden: its material cannot be held). With `neighbours` (per heap, its neighbours at a
// nearby state) the first cells come from cone_cells_near.
HeightSolve solve_heights(std::vector<Cone>& cones, const std::vector<double>& materials, const ConeModel& model,
                          const CellOptions& cell_options, const HeightSolveOptions& options = {},
                          const std::vector<std::vector<int>>& neighbours = {});

// dM/dh at one state, factorised; SolverError if a heap is hidden or the matrix singular. Holds a
// reference to the cells.
class ConstraintLinearisation {
 public:
  explicit ConstraintLinearisation(const std::vector<CellIntegrals>& cells);
  ~ConstraintLinearisation();
  ConstraintLinearisation(const ConstraintLinearisation&) = delete;
  ConstraintLinearisation& operator=(const ConstraintLinearisation&) = delete;

  // The Newton correction dh = -(dM/dh)^-1 (M - M^0) of the heights.
  std::vector<double> height_correction(const std::vector<double>& materials) const;
  // dh/dt holding every material for apex velocities (2 per heap, x then y).
  std::vector<double> height_rates(const std::vector<double>& apex_velocities) const;

 private:
  const std::vector<CellIntegrals>& cells_;
  std::unique_ptr<KluFactorisation> lu_;
};

}  // namespace nvs::coarsen2d
