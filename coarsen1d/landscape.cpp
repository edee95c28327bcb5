#include "landscape.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"

#include <algorithm>

namespace nvs::coarsen1d {

namespace {

// The slope model divides by (l^2 + r^2)(l + r): beyond these lengths that cube overflows (the
// flux then reads 0, the heap freezes, or NaN stops the integrator) or loses its precision. The
// model is scale-free, so a landscape outside them is rescaled, not refused for its physics.
constexpr double shortest_slope_length = 1e-100;
constexpr double longest_slope_length = 1e100;

}  // namespace

double Landscape::total_length() const {
  double total = 0.0;
  for (std::size_t i = 0; i < l.size(); ++i) total += l[i] + r[i];
  return total;
}

Profile reconstruct_profile(const Landscape& landscape, double tan_alpha) {
  Profile p;
  double x = 0.0;
  double z = 0.0;
  for (std::size_t i = 0; i < landscape.size(); ++i) {
    x += landscape.l[i];
    z += tan_alpha * landscape.l[i];
    p.peak_x.push_back(x);
    p.peak_z.push_back(z);
    x += landscape.r[i];
    z -= tan_alpha * landscape.r[i];
    p.valley_x.push_back(x);
    p.valley_z.push_back(z);
  }
  return p;
}

void validate_landscape(const Landscape& landscape, Boundary boundary, const std::string& source) {
  if (landscape.l.size() != landscape.r.size()) throw InputError(source + ": l and r have different lengths");
  if (landscape.l.empty()) throw InputError(source + ": no heaps (need at least 1)");
  for (std::size_t i = 0; i < landscape.size(); ++i) {
    for (const auto& [name, value] : {std::pair{"l", landscape.l[i]}, std::pair{"r", landscape.r[i]}}) {
      if (!std::isfinite(value) || value <= 0.0) {
        throw InputError(source + ": heap " + std::to_string(i) + " has " + name + " = " + format_double(value) +
                         " (slope lengths must be positive and finite)");
      }
      if (value < shortest_slope_length || value > longest_slope_length) {
        throw InputError(source + ": heap " + std::to_string(i) + " has " + name + " = " + format_double(value) +
                         " (slope lengths must lie in [1e-100, 1e100], where the model's cubes of them are exact to "
                         "rounding; rescale the landscape)");
      }
    }
  }
  if (boundary == Boundary::periodic) {
    double sum_l = 0.0, sum_r = 0.0;
    for (std::size_t i = 0; i < landscape.size(); ++i) {
      sum_l += landscape.l[i];
      sum_r += landscape.r[i];
    }
    if (std::abs(sum_l - sum_r) > 1e-12 * (sum_l + sum_r)) {
      throw InputError(source + ": on the periodic ring the landscape must close, but sum l = " + format_double(sum_l) +
                       " and sum r = " + format_double(sum_r) + " (use --bc walls, or rescale)");
    }
  }
}

std::string to_string(Boundary boundary) { return boundary == Boundary::periodic ? "periodic" : "walls"; }

Boundary parse_boundary(const std::string& text, const std::string& source) {
  if (text == "periodic") return Boundary::periodic;
  if (text == "walls") return Boundary::walls;
  throw InputError(source + ": unknown boundary '" + text + "' (expected periodic or walls)");
}

}  // namespace nvs::coarsen1d
