// Weighted power-law fit y = A x^p by weighted least squares of log y on log x (GSL gsl_fit_wlinear),
// with the standard error of log y taken as sigma_y / y. The interval on p uses Student's t with
// n - 2 degrees of freedom and the covariance scaled by the reduced chi-square when that exceeds 1
// (the points scatter more than their error bars say), so it is never narrower than the data allow.
#pragma once

#include <span>

namespace nvs {

struct PowerLawFit {
  double exponent = 0.0;
  double exponent_stderr = 0.0;
  double exponent_ci_lo = 0.0;
  double exponent_ci_hi = 0.0;
  double prefactor = 0.0;
  double chi2_per_dof = 0.0;
  int points = 0;
};

// x > 0, y > 0, sigma_y > 0 required for every point used; throws InputError otherwise.
PowerLawFit fit_power_law(std::span<const double> x, std::span<const double> y,
                          std::span<const double> sigma_y, double confidence);

}  // namespace nvs
