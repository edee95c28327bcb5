#include "chladni_theory/dimensionless_numbers.hpp"

#include "common/error.hpp"
#include "common/validation.hpp"
#include "common/number_format.hpp"
#include "common/units.hpp"

#include <cmath>
#include <numbers>

namespace nvs::chladni {

DimensionlessNumbers dimensionless_numbers(const SetupParameters& s) {
  require_positive_finite(s.d, "--d");
  require_positive_finite(s.rho, "--rho");
  require_positive_finite(s.a, "--a");
  require_positive_finite(s.f, "--f");
  require_positive_finite(s.mu_gas, "--mu-gas");
  require_positive_finite(s.rho_gas, "--rho-gas");
  const double g = gravity_acceleration;
  const double omega = 2.0 * std::numbers::pi * s.f;
  const double nu = s.mu_gas / s.rho_gas;
  DimensionlessNumbers n;
  n.gamma = s.a * omega * omega / g;
  n.B = 18.0 * s.mu_gas * s.a * omega / (s.rho * g * s.d * s.d);
  n.response_time_s = s.rho * s.d * s.d / (18.0 * s.mu_gas);
  n.response_time_over_period = n.response_time_s * s.f;
  n.boundary_layer_m = std::sqrt(2.0 * nu / omega);
  n.amplitude_over_boundary_layer = s.a / n.boundary_layer_m;
  n.particle_reynolds = s.rho_gas * s.a * omega * s.d / s.mu_gas;
  n.history_parameter = s.d / std::sqrt(nu / omega);
  if (n.particle_reynolds >= 1.0) {
    n.warnings.push_back("particle Reynolds number " + format_double(n.particle_reynolds) +
                         " >= 1: B (eq. 5.3) and the response time assume Stokes drag (eq. 5.2) and overestimate the drag");
  }
  if (n.gamma >= 1.0) {
    n.warnings.push_back("Gamma = " + format_double(n.gamma) +
                         " >= 1: particles leave the plate; the gravity-induced inverse pattern (chapter 6) needs Gamma < 1");
  }
  if (n.history_parameter >= 1.0) {
    n.warnings.push_back("d / sqrt(nu/omega) = " + format_double(n.history_parameter) +
                         " >= 1: history (Basset) forces are not negligible, unlike in the thesis's set-up");
  }
  return n;
}

}  // namespace nvs::chladni
