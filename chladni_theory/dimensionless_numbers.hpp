// Dimensionless groups of a particle on a vibrating plate in a gas (thesis sections 5.2 and 6.2):
//   Gamma = a omega^2 / g                           (> 1: particles bounce; < 1: gravity mechanism, ch. 6)
//   B = F_drag / F_g = 18 mu_g a omega / (rho g d^2)  (eq. 5.3; > 1: Stokesian forces dominate, inverse pattern)
//   tau_p / T = rho d^2 f / (18 mu_g)               (particle response time over the period; << 1: follows the gas)
//   delta = sqrt(2 nu / omega), nu = mu_g / rho_g   (Stokes boundary-layer thickness)
//   Re_p = rho_g a omega d / mu_g                   (particle Reynolds number at the plate's speed)
//   d / sqrt(nu / omega)                            (history-force parameter of the thesis's footnote; < 1: negligible)
// and warnings wherever a formula is used outside its validity: B and tau_p assume Stokes drag
// (Re_p < 1); the gravity mechanism needs Gamma < 1.
#pragma once

#include <string>
#include <vector>

namespace nvs::chladni {

struct SetupParameters {
  double d = 0.0;          // particle diameter (m)
  double rho = 0.0;        // particle density (kg/m^3)
  double a = 0.0;          // vibration amplitude (m)
  double f = 0.0;          // frequency (Hz)
  double mu_gas = 1.8e-5;  // dynamic viscosity of the gas (Pa s); air, the thesis's value
  double rho_gas = 1.2;    // gas density (kg/m^3); air at room conditions
};

struct DimensionlessNumbers {
  double gamma = 0.0, B = 0.0;
  double response_time_s = 0.0, response_time_over_period = 0.0;
  double boundary_layer_m = 0.0, amplitude_over_boundary_layer = 0.0;
  double particle_reynolds = 0.0, history_parameter = 0.0;
  std::vector<std::string> warnings;
};

// InputError naming the value unless all parameters are positive and finite.
DimensionlessNumbers dimensionless_numbers(const SetupParameters& setup);

}  // namespace nvs::chladni
