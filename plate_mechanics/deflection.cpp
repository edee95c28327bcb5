#include "plate_mechanics/deflection.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"
#include "common/units.hpp"

#include <cmath>

namespace nvs::plate {

SeriesDeflection series_deflection(const StaticLoadCase& load, double x, double y, double tol) {
  if (!(x >= 0.0 && x <= load.a)) {
    throw InputError("x = " + format_double(x) + ": the point must lie on the plate, 0 <= x <= a = " + format_double(load.a));
  }
  if (!(y >= 0.0 && y <= load.b)) {
    throw InputError("y = " + format_double(y) + ": the point must lie on the plate, 0 <= y <= b = " + format_double(load.b));
  }
  if (!std::isfinite(tol) || tol <= 0.0) throw InputError("tolerance " + format_double(tol) + ": must be positive");
  return load.D > 0.0 ? navier_double_series(load, x, y, tol) : membrane_levy_series(load, x, y, tol);
}

SeriesDeflection self_weight_deflection(const Plate& plate, double x, double y, double tol) {
  const StaticLoadCase load{plate.a, plate.b, bending_stiffness(plate), plate.T,
                            mass_per_area(plate) * gravity_acceleration};
  return series_deflection(load, x, y, tol);
}

SeriesDeflection centre_coefficient(PlateKind kind, double aspect, double tol) {
  if (!std::isfinite(aspect) || aspect <= 0.0) {
    throw InputError("--aspect = " + format_double(aspect) + ": b/a must be positive and finite");
  }
  const StaticLoadCase load = kind == PlateKind::plate ? StaticLoadCase{1.0, aspect, 1.0, 0.0, 1.0}
                                                        : StaticLoadCase{1.0, aspect, 0.0, 1.0, 1.0};
  return series_deflection(load, 0.5, 0.5 * aspect, tol);
}

}  // namespace nvs::plate
