// Area-conserving form of the 1D model (thesis section 4.7, docs/design.md section 4.5). Peaks move by
// eq. 4.1, dx_i/dt = C (l_i - r_i)/(l_i^2 + r_i^2); the heights z_i are not integrated but follow
// from the N constraints that the area under each heap between its valleys,
//   A_i = z_i (l_i + r_i) - tan(alpha) (l_i^2 + r_i^2)/2            (section 4.4),
// keeps its value between merges (summed at a merge), with the valleys of eq. 4.3,
//   xv_i = (x_i + x_{i+1})/2 - (z_{i+1} - z_i)/(2 tan alpha).
// The constraints are solved by Newton's method inside every right-hand-side evaluation; their
// Jacobian dA/dz is (cyclic) tridiagonal and strictly diagonally dominant while the valleys lie
// above the floor, and is factorised with Eigen's SparseLU. z is measured from the floor.
#pragma once

#include "coarsen1d/landscape.hpp"
#include "coarsen1d/ode_system.hpp"

#include <vector>

namespace nvs::coarsen1d {

struct PeakLandscape {
  std::vector<double> x, z;
  bool left_wall_heap = false;
  bool right_wall_heap = false;
  double length = 1.0;  // ring circumference, or wall-to-wall distance
};

// Slope lengths of every heap from peaks via eq. 4.3 (mirror images beyond walls).
void slopes_from_peaks(const PeakLandscape& peaks, Boundary boundary, double tan_alpha, std::vector<double>& l,
                       std::vector<double>& r);

// A_i for every heap.
std::vector<double> heap_areas(const PeakLandscape& peaks, Boundary boundary, double tan_alpha);

// Solves A(z) = target for z given x, starting from peaks.z; throws SolverError if Newton fails.
void solve_heights(PeakLandscape& peaks, const std::vector<double>& target_areas, Boundary boundary, double tan_alpha);

}  // namespace nvs::coarsen1d
