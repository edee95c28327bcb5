#include "power_law_fit.hpp"

#include "error.hpp"
#include "gsl_errors.hpp"
#include "number_format.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fit.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace nvs {

PowerLawFit fit_power_law(std::span<const double> x, std::span<const double> y,
                          std::span<const double> sigma_y, double confidence) {
  if (x.size() != y.size() || x.size() != sigma_y.size()) throw InputError("power-law fit: array sizes differ");
  if (x.size() < 3) throw InputError("power-law fit: need at least 3 points, have " + std::to_string(x.size()));
  std::vector<double> log_x, log_y, weight;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0.0) || !(y[i] > 0.0) || !(sigma_y[i] > 0.0)) {
      throw InputError("power-law fit: point " + std::to_string(i) + " has x = " + format_double(x[i]) +
                       ", y = " + format_double(y[i]) + ", sigma = " + format_double(sigma_y[i]) +
                       " (all must be positive)");
    }
    log_x.push_back(std::log(x[i]));
    log_y.push_back(std::log(y[i]));
    const double sigma_log = sigma_y[i] / y[i];
    weight.push_back(1.0 / (sigma_log * sigma_log));
  }
  double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, chi2 = 0;
  require_gsl_success(gsl_fit_wlinear(log_x.data(), 1, weight.data(), 1, log_y.data(), 1, log_x.size(), &c0, &c1,
                                      &cov00, &cov01, &cov11, &chi2),
                      "power-law fit: weighted least squares of log y on log x (gsl_fit_wlinear)");
  PowerLawFit fit;
  fit.points = static_cast<int>(log_x.size());
  const double dof = static_cast<double>(log_x.size() - 2);
  fit.chi2_per_dof = chi2 / dof;
  fit.exponent = c1;
  fit.prefactor = std::exp(c0);
  fit.exponent_stderr = std::sqrt(cov11 * std::max(1.0, fit.chi2_per_dof));
  const double t = gsl_cdf_tdist_Pinv(0.5 + 0.5 * confidence, dof);
  fit.exponent_ci_lo = c1 - t * fit.exponent_stderr;
  fit.exponent_ci_hi = c1 + t * fit.exponent_stderr;
  return fit;
}

}  // namespace nvs
