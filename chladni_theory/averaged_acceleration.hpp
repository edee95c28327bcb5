// The horizontal acceleration of a sphere rolling on the resonating plate (thesis eq. 6.2-6.7,
// generalised to 2D as in docs/design.md section 7.2), for Gamma < 1 where it never leaves the plate:
//   un-averaged (eq. 6.3-6.5):  a_x(t) = (5/7) (-(g + z_tt)) dz/dx,  a_y(t) = (5/7) (-(g + z_tt)) dz/dy,
//     z_tt = -a omega^2 sin(omega t) X Y at the particle (the convective terms of the thesis's footnote
//     are neglected, as there), 5/7 from the rolling sphere's rotational inertia;
//   cycle-averaged (eq. 6.6):   <a_x> = 5 k pi a^2 omega^2 / (14 Lx) sin(k pi x/Lx) cos(k pi x/Lx) sin^2(l pi y/Ly),
//                               <a_y> = 5 l pi a^2 omega^2 / (14 Ly) sin^2(k pi x/Lx) sin(l pi y/Ly) cos(l pi y/Ly),
// directed to the anti-nodes, zero on nodal lines and at anti-nodes. The closed form is checked, not
// trusted: numerically_averaged_acceleration averages the un-averaged expression over one period by
// GSL adaptive Gauss-Kronrod quadrature.
#pragma once

#include "chladni_theory/plate_mode.hpp"

namespace nvs::chladni {

struct Acceleration {
  double ax = 0.0, ay = 0.0;  // m/s^2
};

// Eq. 6.3-6.5 at a fixed point and time t.
Acceleration instantaneous_acceleration(const PlateMode& mode, double x, double y, double t);

// Eq. 6.6 (2D).
Acceleration averaged_acceleration(const PlateMode& mode, double x, double y);

struct NumericalAverage {
  Acceleration value;
  Acceleration abserr;  // GSL's error estimates
  int evaluations = 0;
};

NumericalAverage numerically_averaged_acceleration(const PlateMode& mode, double x, double y, double rel_tol);

}  // namespace nvs::chladni
