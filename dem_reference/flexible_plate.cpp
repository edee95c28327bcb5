#include "dem_reference/flexible_plate.hpp"

#include "plate_mechanics/deflection.hpp"
#include "plate_mechanics/plate.hpp"

#include <cmath>
#include <numbers>

namespace nvs::dem {

SurfacePoint FlexiblePlate::at(double x, double y, double t) const {
  constexpr double pi = std::numbers::pi;
  const double kx = k * pi / Lx, ly = l * pi / Ly;
  const double sx = std::sin(kx * x), cx = std::cos(kx * x), sy = std::sin(ly * y), cy = std::cos(ly * y);
  const double s = std::sin(omega * t + phase), c = std::cos(omega * t + phase);
  SurfacePoint p{z0 + amplitude * s * sx * sy, amplitude * s * kx * cx * sy, amplitude * s * ly * sx * cy,
                 amplitude * omega * c * sx * sy};
  for (const auto& term : bending) {
    const double mx = term.m * pi / Lx, ny = term.n * pi / Ly;
    p.height -= term.coefficient * std::sin(mx * x) * std::sin(ny * y);
    p.slope_x -= term.coefficient * mx * std::cos(mx * x) * std::sin(ny * y);
    p.slope_y -= term.coefficient * ny * std::sin(mx * x) * std::cos(ny * y);
  }
  return p;
}

double FlexiblePlate::highest() const { return z0 + std::abs(amplitude); }

double FlexiblePlate::steepest_slope() const {
  constexpr double pi = std::numbers::pi;
  double slope = std::abs(amplitude) * pi * std::hypot(k / Lx, l / Ly);
  for (const auto& term : bending) slope += std::abs(term.coefficient) * pi * std::hypot(term.m / Lx, term.n / Ly);
  return slope;
}

std::vector<FlexiblePlate::BendingTerm> self_weight_bending(const plate::Plate& plate, double gravity,
                                                            double relative_cutoff) {
  constexpr double pi = std::numbers::pi;
  const double D = plate::bending_stiffness(plate);
  const double p = plate::mass_per_area(plate) * gravity;
  auto coefficient = [&](int m, int n) {
    const double lambda = std::pow(m * pi / plate.a, 2) + std::pow(n * pi / plate.b, 2);
    return 16.0 * p / (pi * pi * m * n) / (plate.T * lambda + D * lambda * lambda);  // eq. 6.19
  };
  const double first = coefficient(1, 1);
  std::vector<FlexiblePlate::BendingTerm> terms;
  for (int m = 1; coefficient(m, 1) >= relative_cutoff * first; m += 2) {
    for (int n = 1; coefficient(m, n) >= relative_cutoff * first; n += 2) terms.push_back({m, n, coefficient(m, n)});
  }
  return terms;
}

}  // namespace nvs::dem
