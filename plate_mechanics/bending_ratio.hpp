// The ratio of self-weight bending to the largest sub-g vibration amplitude (thesis eq. 6.8-6.10):
//     R = d_bend / a_max,   d_bend = w(a/2, b/2) under p = rho g h,   a_max = g / omega_kl^2.
// Evaluated directly for any plate, membrane or stressed plate and mode (the square-plate closed
// forms 0.00406 (k^2 + l^2)^2 pi^4 and 0.0737 (k^2 + l^2) pi^2 are special cases, used in the tests),
// in vacuum or in air (omega from the self-consistent added-mass balance). The air adds no static
// load, so d_bend is the same in both; only omega, hence a_max, changes.
#pragma once

#include "plate_mechanics/deflection.hpp"
#include "plate_mechanics/natural_frequency.hpp"

#include <optional>

namespace nvs::plate {

struct BendingRatio {
  double R = 0.0;
  double d_bend = 0.0;         // centre deflection under the plate's own weight (m)
  double d_bend_error = 0.0;   // its series error bound
  double a_max = 0.0;          // g / omega^2 (m)
  double omega = 0.0;          // rad/s (in air when air is given)
  double omega_vacuum = 0.0;   // rad/s
  double added_mass = 0.0;     // kg/m^2 (0 in vacuum)
};

BendingRatio bending_ratio(const Plate& plate, int k, int l, const std::optional<AirLoading>& air, double tol);

}  // namespace nvs::plate
