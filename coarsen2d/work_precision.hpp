// Work-precision study of the 2D cone model (docs/coarsen2d.md gives the numbers).
//   Cell integrals: the cells of a random N-heap state by Gauss-Legendre rules of 4 ... 24 points per
//   arc piece and partition tolerances 1e-6 ... 1e-15, against a reference of 32 points at 1e-16.
//   The error of one heap is the largest of the relative errors of its area, I3 and material and of
//   |(Ic, Is)| against I3 / sqrt(area) (Ic, Is vanish in symmetric cells); a row gives the largest
//   over the heaps, with the time per cone_cells call (calls repeated for at least 0.1 s).
//   Merge times: one realisation on the grid layout with each height method at rtol 1e-4 ... 1e-11,
//   and with 8 and 12 quadrature points at rtol 1e-10, against a reference by the index-reduced
//   method at rtol 1e-12 with 16 points, whose own uncertainty is its difference from the Newton
//   method at the same tolerance. Errors are compared over the leading merges that match the
//   reference's (same heap into the same heap).
#pragma once

#include "coarsen2d/cone_dynamics.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace nvs::coarsen2d {

struct CellPrecisionRow {
  int quadrature_points = 0;
  double quadrature_tolerance = 0.0;
  double max_relative_error = 0.0;
  double seconds_per_call = 0.0;
};

struct MergePrecisionRow {
  HeightMethod heights = HeightMethod::index_reduced;
  int quadrature_points = 0;
  double rtol = 0.0;
  double max_relative_error = 0.0;
  double wall_time_s = 0.0;
  long long steps = 0, rhs_evaluations = 0;
  int matching_merges = 0;
};

struct ConeWorkPrecision {
  std::vector<CellPrecisionRow> cells;
  std::vector<MergePrecisionRow> merges;
  std::size_t reference_merges = 0;
  double reference_newton_difference = 0.0;  // largest relative merge-time difference, Newton vs reference
  int reference_newton_matching_merges = 0;
};

// cell_heaps: heaps of the random state whose cells are integrated; heaps: N0 (a square) of the
// realisation whose merge times are compared; seed: of both states.
ConeWorkPrecision cone_work_precision(int cell_heaps, int heaps, std::uint64_t seed);

}  // namespace nvs::coarsen2d
