#include "plate_mechanics/bending_ratio.hpp"

#include "common/units.hpp"

namespace nvs::plate {

BendingRatio bending_ratio(const Plate& plate, int k, int l, const std::optional<AirLoading>& air, double tol) {
  BendingRatio result;
  result.omega_vacuum = natural_angular_frequency(plate, k, l);
  result.omega = result.omega_vacuum;
  if (air) {
    const AirFrequency in_air = natural_angular_frequency_in_air(plate, k, l, *air);
    result.omega = in_air.omega;
    result.added_mass = in_air.added_mass;
  }
  const SeriesDeflection centre = self_weight_deflection(plate, 0.5 * plate.a, 0.5 * plate.b, tol);
  result.d_bend = centre.w;
  result.d_bend_error = centre.error_estimate;
  result.a_max = gravity_acceleration / (result.omega * result.omega);
  result.R = result.d_bend / result.a_max;
  return result;
}

}  // namespace nvs::plate
