// The gas of the GD-CFD engine (thesis section 2.5): an isothermal ideal gas, rho_g = p M / (R T)
// (eq. 2.14), Newtonian with a constant dynamic viscosity. The defaults are air at 20 C and one
// atmosphere.
#pragma once

namespace nvs::dem::gas {

inline constexpr double gas_constant = 8.314462618;  // J / (mol K), CODATA 2018 (the thesis rounds to 8.314)

struct GasProperties {
  double viscosity = 1.8e-5;     // Pa s
  double molar_mass = 0.029;     // kg / mol
  double temperature = 293.0;    // K
  double pressure = 101325.0;    // Pa: the initial (and reference) pressure

  // d rho / d p of eq. 2.14: the inverse square of the isothermal sound speed.
  double compressibility() const { return molar_mass / (gas_constant * temperature); }
  double density(double p) const { return p * compressibility(); }
};

}  // namespace nvs::dem::gas
