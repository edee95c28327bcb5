#include "plate_mechanics/plate.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"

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

namespace {

void require_positive(double value, std::string_view name, std::string_view where) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InputError(std::string(where) + ": " + std::string(name) + " = " + format_double(value) +
                     ": must be positive and finite");
  }
}

}  // namespace

void validate_plate(const Plate& plate, std::string_view where) {
  require_positive(plate.a, "a", where);
  require_positive(plate.b, "b", where);
  require_positive(plate.h, "h", where);
  require_positive(plate.rho, "rho", where);
  if (plate.kind == PlateKind::plate) {
    require_positive(plate.E, "E", where);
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
