// The resonating plate of thesis chapter 6 as a DEM boundary: a plate [0, Lx] x [0, Ly] pinned at
// its rim whose mid-surface is
//     z_s(x, y, t) = z0 + a sin(omega t + phase) sin(k pi x / Lx) sin(l pi y / Ly) - w(x, y),
// with w the optional static self-weight bending (plate_mechanics' Navier series, eq. 6.14-6.22,
// truncated where its terms fall below a stated fraction of the centre deflection).
// Contact uses the surface's local normal n = (-dz_s/dx, -dz_s/dy, 1) / |.| and its local vertical
// velocity dz_s/dt. The gap along that normal is (z - z_s) cos(theta) with cos(theta) = n_z, exact
// for a plane and correct to second order in the slope for the curved surface; the plate's slopes are
// of order a k pi / L ~ 1e-3 in the scenes of chapter 6. Particles beyond the rim do not touch it.
#pragma once

#include "dem_reference/vec3.hpp"

#include <vector>

namespace nvs::plate {
struct Plate;
}

namespace nvs::dem {

struct SurfacePoint {
  double height = 0.0;          // z_s
  double slope_x = 0.0, slope_y = 0.0;
  double vertical_velocity = 0.0;
};

struct FlexiblePlate {
  struct BendingTerm {
    int m = 1, n = 1;
    double coefficient = 0.0;  // m; w = sum coefficient sin(m pi x/Lx) sin(n pi y/Ly)
  };
  double Lx = 0.62, Ly = 0.62;
  int k = 2, l = 2;
  double amplitude = 0.0;  // a (m)
  double omega = 0.0;      // rad/s
  double phase = 0.0;
  double z0 = 0.0;
  std::vector<BendingTerm> bending;

  bool covers(double x, double y) const { return x >= 0.0 && x <= Lx && y >= 0.0 && y <= Ly; }
  SurfacePoint at(double x, double y, double t) const;
  // Bounds over the plate and all times: the highest point z0 + |a| (the bending sags) and the
  // steepest slope |grad z_s|.
  double highest() const;
  double steepest_slope() const;
};

// The Navier series of the plate's self-weight deflection (load rho g h), odd m, n, keeping every
// term larger than relative_cutoff times the first; each coefficient is the series term of
// plate_mechanics/deflection.hpp.
std::vector<FlexiblePlate::BendingTerm> self_weight_bending(const plate::Plate& plate, double gravity,
                                                            double relative_cutoff);

}  // namespace nvs::dem
