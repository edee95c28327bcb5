#include "plate_mechanics/natural_frequency.hpp"

#include "common/brent_solver.hpp"
#include "common/error.hpp"
#include "common/number_format.hpp"

#include <gsl/gsl_errno.h>

#include <cmath>
#include <numbers>
#include <string>

namespace nvs::plate {

namespace {

constexpr double pi = std::numbers::pi;
constexpr int max_brent_iterations = 200;
constexpr double brent_rel_tol = 1e-15;

struct AirBalance {
  double mass_per_area, stiffness, rho_air, bulk_modulus, K2, sides;
};

// omega^2 (rho h + rho_add(omega^2)) - (T K^2 + D K^4), increasing in u = omega^2.
double air_balance(double u, void* params) {
  const auto& p = *static_cast<const AirBalance*>(params);
  const double added = p.sides * p.rho_air / std::sqrt(p.K2 - u * p.rho_air / p.bulk_modulus);
  return u * (p.mass_per_area + added) - p.stiffness;
}

}  // namespace

AirWavenumber parse_air_wavenumber(std::string_view text, std::string_view option) {
  if (text == "mode") return AirWavenumber::mode;
  if (text == "thesis") return AirWavenumber::thesis;
  throw InputError(std::string(option) + " = " + std::string(text) + ": must be mode or thesis");
}

void validate_air_loading(const AirLoading& air, std::string_view where) {
  if (!std::isfinite(air.rho_air) || air.rho_air <= 0.0) {
    throw InputError(std::string(where) + ": --rho-air = " + format_double(air.rho_air) + ": must be positive");
  }
  if (!std::isfinite(air.bulk_modulus) || air.bulk_modulus <= 0.0) {
    throw InputError(std::string(where) + ": --bulk-modulus = " + format_double(air.bulk_modulus) + ": must be positive");
  }
  if (air.sides != 1 && air.sides != 2) {
    throw InputError(std::string(where) + ": --air-sides = " + std::to_string(air.sides) + ": must be 1 or 2");
  }
}

double mode_wavenumber_squared(const Plate& plate, int k, int l) {
  if (k < 1) throw InputError("--k = " + std::to_string(k) + ": mode numbers start at 1");
  if (l < 1) throw InputError("--l = " + std::to_string(l) + ": mode numbers start at 1");
  const double alpha = k * pi / plate.a, beta = l * pi / plate.b;
  return alpha * alpha + beta * beta;
}

double natural_angular_frequency(const Plate& plate, int k, int l) {
  const double K2 = mode_wavenumber_squared(plate, k, l);
  return std::sqrt((plate.T * K2 + bending_stiffness(plate) * K2 * K2) / mass_per_area(plate));
}

AirFrequency natural_angular_frequency_in_air(const Plate& plate, int k, int l, const AirLoading& air) {
  const double K2 = mode_wavenumber_squared(plate, k, l);
  const double K2_air = air.wavenumber == AirWavenumber::mode ? K2 : 4.0 * K2;
  AirBalance balance{mass_per_area(plate), plate.T * K2 + bending_stiffness(plate) * K2 * K2, air.rho_air,
                     air.bulk_modulus, K2_air, static_cast<double>(air.sides)};
  // The root lies below the vacuum value (the added mass only lowers omega) and below the
  // radiation limit, where the balance diverges to +infinity.
  const double radiation_limit = K2_air * air.bulk_modulus / air.rho_air;
  const double u_vacuum = balance.stiffness / balance.mass_per_area;
  double upper = u_vacuum;
  if (upper >= radiation_limit) {
    upper = radiation_limit * (1.0 - 1e-15);
    if (air_balance(upper, &balance) <= 0.0) {
      throw SolverError("the " + std::to_string(k) + "x" + std::to_string(l) +
                        " mode is above the acoustic coincidence limit (omega/K_air exceeds the speed of sound "
                        "sqrt(B/rho_air)): eq. 6.10 has no real added mass, the mode radiates");
    }
  }
  const std::string what = "in-air frequency of the " + std::to_string(k) + "x" + std::to_string(l) + " mode";
  gsl_function f{&air_balance, &balance};
  BrentSolver solver(what);
  if (!solver.start(f, 0.0, upper)) {
    throw SolverError(what + ": the frequency balance does not change sign on [0, " + format_double(upper) + "]");
  }
  int iterations = 0;
  bool converged = false;
  while (!converged && iterations < max_brent_iterations) {
    ++iterations;
    solver.iterate();
    converged = gsl_root_test_interval(solver.lower(), solver.upper(), 0.0, brent_rel_tol) == GSL_SUCCESS;
  }
  if (!converged) {
    throw SolverError(what + ": Brent iteration did not converge in " + std::to_string(max_brent_iterations) + " iterations");
  }
  const double u = solver.root();
  AirFrequency result;
  result.omega = std::sqrt(u);
  result.added_mass = balance.sides * air.rho_air / std::sqrt(K2_air - u * air.rho_air / air.bulk_modulus);
  result.wavenumber = std::sqrt(K2_air);
  result.iterations = iterations;
  return result;
}

}  // namespace nvs::plate
