// Levy's single series for the membrane (D = 0, T > 0). For each odd m the inner sum of the Navier
// series is the Fourier sine series of the solution of T (f'' - alpha_m^2 f) = -4 p / (pi m) with
// f(0) = f(b) = 0, so
//     sum_n 4 sin(beta_n y) / (pi n (alpha^2 + beta_n^2)) = (1 - cosh(alpha eta) / cosh(alpha b/2)) / alpha^2,
// eta = y - b/2; and sum_m 4 a^2 sin(alpha_m x) / (pi^3 m^3) = x (a - x) / 2 (the string under load).
// Hence
//     w = (p / T) [ x (a - x) / 2 - sum_{m odd} 4 a^2 / (pi^3 m^3) rho_m(y) sin(alpha_m x) ],
//     rho_m = cosh(alpha_m eta) / cosh(alpha_m b / 2) <= 2 exp(-alpha_m d),  d = min(y, b - y),
// whose tail after m = M is bounded by a geometric series. The series runs along the side for which
// it converges faster (x and y swap roles by symmetry).
#include "plate_mechanics/compensated_sum.hpp"
#include "plate_mechanics/deflection.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace nvs::plate {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double unit_roundoff = std::numeric_limits<double>::epsilon() / 2.0;
constexpr long long max_terms = 50'000'000;

}  // namespace

SeriesDeflection membrane_levy_series(const StaticLoadCase& load, double x, double y, double tol) {
  SeriesDeflection result;
  result.method = "levy-single-series";
  double a = load.a, b = load.b;
  if (x == 0.0 || x == a || y == 0.0 || y == b) {
    result.converged = true;
    return result;
  }
  // Geometric rate exp(-pi d / a) per term: run along x if y is further (relative) from its rim.
  if (std::min(x, a - x) / b > std::min(y, b - y) / a) {
    std::swap(x, y);
    std::swap(a, b);
  }
  const double d = std::min(y, b - y);
  const double eta = std::abs(y - 0.5 * b);
  const double scale = load.p / load.T;
  const double string = 0.5 * x * (a - x);
  const double q = std::exp(-2.0 * pi * d / a);

  CompensatedSum series;
  double rounding = 8.0 * string;
  double tail = 0.0;
  long long terms = 0;
  for (long long m = 1;; m += 2) {
    const double md = static_cast<double>(m);
    const double alpha = md * pi / a;
    const double rho = std::exp(-alpha * d) * (1.0 + std::exp(-2.0 * alpha * eta)) / (1.0 + std::exp(-alpha * b));
    const double term = 4.0 * a * a / (pi * pi * pi * md * md * md) * rho * std::sin(alpha * x);
    series.add(term);
    rounding += std::abs(term) * (16.0 + pi * md);
    ++terms;
    tail = 8.0 * a * a / (pi * pi * pi * md * md * md) * std::exp(-alpha * d) * q / (1.0 - q);
    const double w = scale * (string - series.value());
    const double round_bound = scale * unit_roundoff * rounding + 2.0 * unit_roundoff * std::abs(w);
    if (scale * tail <= std::max(0.5 * tol * std::abs(w), round_bound) || terms >= max_terms) {
      result.w = w;
      result.error_estimate = scale * tail + round_bound;
      break;
    }
  }
  result.terms = terms;
  result.converged = result.error_estimate <= tol * std::abs(result.w);
  return result;
}

}  // namespace nvs::plate
