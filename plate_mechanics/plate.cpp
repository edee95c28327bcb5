#include "plate_mechanics/plate.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"
#include "common/validation.hpp"

#include <cmath>

namespace nvs::plate {

PlateKind parse_plate_kind(std::string_view text, std::string_view option) {
  if (text == "plate") return PlateKind::plate;
  if (text == "membrane") return PlateKind::membrane;
  throw InputError(std::string(option) + " = " + std::string(text) + ": must be plate or membrane");
}

std::string to_string(PlateKind kind) { return kind == PlateKind::plate ? "plate" : "membrane"; }

double bending_stiffness(const Plate& plate) {
  if (plate.kind == PlateKind::membrane) return 0.0;
  return plate.E * plate.h * plate.h * plate.h / (12.0 * (1.0 - plate.nu * plate.nu));
}

double mass_per_area(const Plate& plate) { return plate.rho * plate.h; }

void validate_plate(const Plate& plate, std::string_view where) {
  require_positive_finite(plate.a, std::string(where) + ": a");
  require_positive_finite(plate.b, std::string(where) + ": b");
  require_positive_finite(plate.h, std::string(where) + ": h");
  require_positive_finite(plate.rho, std::string(where) + ": rho");
  if (plate.kind == PlateKind::plate) {
    require_positive_finite(plate.E, std::string(where) + ": E");
    // Positive definiteness of the isotropic elastic energy needs -1 < nu < 1/2.
    if (!std::isfinite(plate.nu) || plate.nu <= -1.0 || plate.nu >= 0.5) {
      throw InputError(std::string(where) + ": nu = " + format_double(plate.nu) +
                       ": Poisson's ratio must lie in (-1, 0.5)");
    }
  }
  if (!std::isfinite(plate.T) || plate.T < 0.0) {
    throw InputError(std::string(where) + ": T = " + format_double(plate.T) + ": tension must be non-negative and finite");
  }
  if (plate.kind == PlateKind::membrane && plate.T <= 0.0) {
    throw InputError(std::string(where) + ": T = " + format_double(plate.T) +
                     ": a membrane (no bending stiffness) needs a positive tension --T");
  }
}

}  // namespace nvs::plate
