// Brute-force reference for the cells of a landscape of equal-slope cones (heaps), for tests only.
// Cone i has apex c_i = (x_i, y_i), height h_i and surface z_i(p) = h_i - s |p - c_i|, s = tan(alpha);
// the landscape is the upper envelope max_i z_i over the box [0, L]^2, whose edges cut the cells.
// With r_v(theta) the distance from c_i to the edge of its cell along direction theta, the cell
// integrals over theta in [0, 2 pi) are
//   area = int r_v^2/2,  Ic = int r_v^2 cos,  Is = int r_v^2 sin,  I3 = int r_v^3,
//   volume = int (h_i r_v^2/2 - s r_v^3/3),  material = the same with r_v -> min(r_v, h_i/s).
// Method: r_v by casting rays (Brent's method on z_i - max_j z_j along the ray) and GSL adaptive
// quadrature in theta between located kinks; the envelope volume by nested Cartesian quadrature.
// It shares nothing with coarsen2d: no bisector formula, no cell vertices, no code.
#pragma once

#include <vector>

namespace nvs::reference {

struct BruteCone {
  double x = 0.0, y = 0.0, h = 0.0;
};

struct BruteCell {
  bool hidden = false;  // the cell is empty: the apex is on or under another cone; all integrals are 0
  double area = 0.0, Ic = 0.0, Is = 0.0, I3 = 0.0, volume = 0.0, material = 0.0;
};

// Cell integrals of every cone (same order as `cones`) by ray casting and adaptive quadrature, each
// to relative tolerance `rel_tol` (Ic, Is and volume, which can cancel, relative to the integral
// of their absolute value). Throws std::invalid_argument unless L, tan_alpha > 0, rel_tol is in
// [50 DBL_EPSILON, 1) (GSL's floor), there is at least one cone, every apex lies in the closed box
// and no two cones are identical; std::runtime_error if a root search or a quadrature fails.
std::vector<BruteCell> brute_force_cells(const std::vector<BruteCone>& cones, double L, double tan_alpha,
                                         double rel_tol);

// The signed volume under the envelope, int int_box max_i z_i dx dy, by nested 1D adaptive
// quadrature in Cartesian coordinates (not via the cells' polar integrals), to about `rel_tol`.
// Same arguments, checks and exceptions as brute_force_cells.
double brute_force_envelope_volume(const std::vector<BruteCone>& cones, double L, double tan_alpha,
                                   double rel_tol);

}  // namespace nvs::reference
