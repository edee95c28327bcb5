// Natural angular frequencies of the k x l mode w = sin(k pi x / a) sin(l pi y / b) sin(omega t) of a
// simply supported plate, membrane or stressed plate (thesis eq. 6.23-6.28):
//     omega_kl^2 = (T K^2 + D K^4) / (rho h),   K^2 = (k pi / a)^2 + (l pi / b)^2,
// and in air, where the fluid adds a mass per area (eq. 6.10)
//     rho_add = sides rho_air / sqrt(K_air^2 - omega^2 rho_air / B_air),
// so that omega^2 (rho h + rho_add(omega)) = T K^2 + D K^4 with omega on both sides. The left side is
// increasing in omega^2 on [0, K_air^2 B_air / rho_air), so the root is unique; it is found by GSL's
// Brent solver. Above that bound the sqrt turns imaginary: the mode radiates sound and has no
// real added mass (a SolverError says so).
//
// The wavenumber question (docs/design.md section 6.4). The mode's spatial wavenumber is |grad phase|
// with lap w = -K^2 w, i.e. K = pi sqrt(k^2 / a^2 + l^2 / b^2) = pi sqrt(k^2 + l^2) / L on a square.
// The thesis writes k_kl = 2 pi sqrt(k^2 + l^2) / L, twice that (it would be right if k and l counted
// whole wavelengths). `mode` (the default) uses K; `thesis` uses 2 K, to reproduce the text. eq. 6.10
// is the one-sided (fluid half-space) added mass; a membrane with air on both faces has `sides` = 2.
// docs/plate_chladni.md gives the numbers.
#pragma once

#include "plate_mechanics/plate.hpp"

#include <string_view>

namespace nvs::plate {

enum class AirWavenumber { mode, thesis };

AirWavenumber parse_air_wavenumber(std::string_view text, std::string_view option);

struct AirLoading {
  double rho_air = 1.2;         // kg/m^3
  double bulk_modulus = 1.42e5; // Pa (adiabatic, gamma p0 at 1 atm)
  int sides = 1;                // faces of the plate in contact with air (eq. 6.10 is one)
  AirWavenumber wavenumber = AirWavenumber::mode;
};

void validate_air_loading(const AirLoading& air, std::string_view where);

// K^2 = (k pi / a)^2 + (l pi / b)^2. InputError unless k, l >= 1.
double mode_wavenumber_squared(const Plate& plate, int k, int l);

// omega_kl in vacuum (eq. 6.26).
double natural_angular_frequency(const Plate& plate, int k, int l);

struct AirFrequency {
  double omega = 0.0;          // rad/s, self-consistent
  double added_mass = 0.0;     // rho_add at that omega (kg/m^2)
  double wavenumber = 0.0;     // K_air used in eq. 6.10 (1/m)
  int iterations = 0;          // Brent iterations
};

AirFrequency natural_angular_frequency_in_air(const Plate& plate, int k, int l, const AirLoading& air);

}  // namespace nvs::plate
