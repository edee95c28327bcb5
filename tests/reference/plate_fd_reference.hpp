// Independent reference for the static stressed plate, for tests only. It solves
//   D lap(lap(w)) - T lap(w) = p   on [0,a] x [0,b], uniform load p,
// simply supported (w = 0 and lap(w) = 0 on the rim; for the membrane D = 0 only w = 0), by
// finite differences: two second-order solves with the 5-point Laplacian (a Helmholtz-type one for
// v = lap(w), then a Poisson one for w), on two nested grids combined by Richardson extrapolation.
// It shares nothing with plate_mechanics/: no series, no shared code or types.
#pragma once

namespace nvs::reference {

struct FdPlateResult {
  double w = 0.0;               // Richardson-extrapolated deflection (4 w_fine - w_coarse) / 3
  double error_estimate = 0.0;  // |w_fine - w_coarse| / 3, see fd_plate_deflection
  int nx = 0, ny = 0;           // interior nodes of the FINE grid along x and y
};

// Deflection at (x, y) of the simply supported a x b plate under uniform load p.
// n = interior nodes along the shorter side of the coarse grid (the fine grid has 2n+1); the other
// side gets nodes in proportion so that hx ~ hy. Every coarse node is a fine node, so choosing n
// with (x, y) on a coarse node (e.g. n odd for the centre) avoids interpolation altogether; off the
// nodes the grid values (with the zero rim) are interpolated by 4 x 4-point Lagrange, exact at nodes.
// error_estimate is the usual Richardson estimate of the error of the un-extrapolated fine-grid
// value; the returned extrapolated w is normally far more accurate than that, so the estimate is
// a conservative bound, not a sharp one.
// Throws std::invalid_argument for a, b <= 0, n < 3, D or T negative (or both zero), non-finite
// input, or (x, y) outside [0,a] x [0,b]; std::runtime_error if a sparse factorization or solve fails.
FdPlateResult fd_plate_deflection(double a, double b, double D, double T, double p, double x, double y, int n);

}  // namespace nvs::reference
