#include "chladni_theory/averaged_acceleration.hpp"

#include "common/gsl_errors.hpp"
#include "common/units.hpp"

#include <gsl/gsl_integration.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

namespace nvs::chladni {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double rolling_factor = 5.0 / 7.0;  // eq. 6.5
constexpr std::size_t quadrature_limit = 100;

struct ModeFactors {
  double X, Y, dX, dY;  // sin(k pi x/Lx), sin(l pi y/Ly) and their derivatives
};

ModeFactors factors(const PlateMode& mode, double x, double y) {
  const double kx = mode.k * pi / mode.Lx, ly = mode.l * pi / mode.Ly;
  return {std::sin(kx * x), std::sin(ly * y), kx * std::cos(kx * x), ly * std::cos(ly * y)};
}

struct Integrand {
  const PlateMode* mode;
  double x, y;
  bool y_component;
};

double component(double t, void* params) {
  const auto& p = *static_cast<const Integrand*>(params);
  const Acceleration acc = instantaneous_acceleration(*p.mode, p.x, p.y, t);
  return p.y_component ? acc.ay : acc.ax;
}

}  // namespace

Acceleration instantaneous_acceleration(const PlateMode& mode, double x, double y, double t) {
  const ModeFactors m = factors(mode, x, y);
  const double a = mode.amplitude(), omega = mode.omega();
  const double s = std::sin(omega * t);
  const double z_tt = -a * omega * omega * s * m.X * m.Y;
  const double weight_per_mass = -(gravity_acceleration + z_tt);  // eq. 6.3, W / m
  return {rolling_factor * weight_per_mass * a * s * m.dX * m.Y, rolling_factor * weight_per_mass * a * s * m.X * m.dY};
}

Acceleration averaged_acceleration(const PlateMode& mode, double x, double y) {
  const ModeFactors m = factors(mode, x, y);
  const double a = mode.amplitude(), omega = mode.omega();
  // <sin^2(omega t)> = 1/2 leaves (5/14) a^2 omega^2 times the mode's X dX Y^2 (eq. 6.6).
  const double c = 0.5 * rolling_factor * a * a * omega * omega;
  return {c * m.X * m.dX * m.Y * m.Y, c * m.X * m.X * m.Y * m.dY};
}

NumericalAverage numerically_averaged_acceleration(const PlateMode& mode, double x, double y, double rel_tol) {
  const double period = 1.0 / mode.f;
  std::unique_ptr<gsl_integration_workspace, decltype(&gsl_integration_workspace_free)> owned_workspace(
      require_gsl_allocation(gsl_integration_workspace_alloc(quadrature_limit), "cycle average of eq. 6.5: quadrature workspace"),
      &gsl_integration_workspace_free);
  gsl_integration_workspace* workspace = owned_workspace.get();
  NumericalAverage result;
  for (bool y_component : {false, true}) {
    Integrand params{&mode, x, y, y_component};
    gsl_function f{&component, &params};
    double value = 0.0, abserr = 0.0;
    // The integrand is a trigonometric polynomial whose average may vanish exactly (on nodal lines),
    // so a small absolute tolerance scaled by the largest term, g times the slope, is needed too.
    const double scale = gravity_acceleration * mode.amplitude() * (mode.k * pi / mode.Lx + mode.l * pi / mode.Ly);
    require_gsl_success(gsl_integration_qag(&f, 0.0, period, 1e-3 * rel_tol * scale * period, rel_tol, quadrature_limit,
                                            GSL_INTEG_GAUSS61, workspace, &value, &abserr),
                        std::string("cycle average of eq. 6.5: quadrature of a_") + (y_component ? "y" : "x") + " over one period");
    result.evaluations += static_cast<int>(61 * (2 * workspace->size - 1));  // GK61 per interval, bisections add two
    (y_component ? result.value.ay : result.value.ax) = value / period;
    (y_component ? result.abserr.ay : result.abserr.ax) = abserr / period;
  }
  return result;
}

}  // namespace nvs::chladni
