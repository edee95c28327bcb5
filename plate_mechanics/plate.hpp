// A simply supported rectangular plate a x b (pinned along its rim), thickness h, of an isotropic
// material (E, nu, rho), under in-plane tension T per unit length (thesis appendix A, eq. 6.11-6.14).
// `plate` keeps the bending stiffness D = E h^3 / (12 (1 - nu^2)) (eq. 6.13); `membrane` drops it
// (D = 0) and then needs T > 0. A stressed plate is a plate with T > 0.
#pragma once

#include <string>
#include <string_view>

namespace nvs::plate {

enum class PlateKind { plate, membrane };

PlateKind parse_plate_kind(std::string_view text, std::string_view option);
std::string to_string(PlateKind kind);

struct Plate {
  double a = 0.0;      // side along x (m)
  double b = 0.0;      // side along y (m)
  double h = 0.0;      // thickness (m)
  double E = 0.0;      // Young's modulus (Pa)
  double nu = 0.0;     // Poisson's ratio
  double rho = 0.0;    // density (kg/m^3)
  double T = 0.0;      // tension per unit length (N/m)
  PlateKind kind = PlateKind::plate;
};

// Eq. 6.13; zero for a membrane.
double bending_stiffness(const Plate& plate);

// rho h (kg/m^2): the mass per area, and with g the self-weight load p = rho g h of appendix A.
double mass_per_area(const Plate& plate);

// InputError naming the offending value unless every dimension and modulus is positive and finite,
// -1 < nu < 0.5, T >= 0, and a membrane has T > 0. `where` says where the values came from.
void validate_plate(const Plate& plate, std::string_view where);

}  // namespace nvs::plate
