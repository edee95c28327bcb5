// Static deflection of a simply supported rectangular plate [0, a] x [0, b] under a uniform load p
// (thesis chapter 6, appendix A, eq. 6.14-6.22; docs/design.md section 6.1):
//     T lap w - D lap^2 w + p = 0,   w = lap w = 0 on the rim,
// whose Navier solution is the double sine series over odd m, n
//     w(x, y) = sum 16 p / (pi^2 m n) sin(alpha_m x) sin(beta_n y) / g(alpha_m^2 + beta_n^2),
//     g(lambda) = T lambda + D lambda^2,   alpha_m = m pi / a,   beta_n = n pi / b.
// Two summation methods, each with a rigorous bound on what it leaves out:
//   D > 0 (plate, stressed plate): the double series itself (navier_series.cpp); its terms fall off
//     as 1/(m n lambda^2), and the tails are bounded by integrals of g's lower bounds.
//   D = 0 (membrane): the double series converges so slowly (terms ~ 1/(m n lambda)) that 1e-12
//     would take ~1e12 terms. Its inner sum over n is done exactly instead (Levy's single series,
//     membrane_series.cpp), which converges geometrically; this replaces a Levin u-transform, whose
//     error estimate would not be a bound.
// Both return the deflection, a bound on its error (truncation plus floating-point rounding), and
// the number of terms summed. `tol` is relative to |w|; a point on the rim has w = 0 exactly.
#pragma once

#include "plate_mechanics/plate.hpp"

#include <string>

namespace nvs::plate {

struct StaticLoadCase {
  double a = 0.0, b = 0.0;  // sides (m)
  double D = 0.0;           // bending stiffness (N m)
  double T = 0.0;           // tension per length (N/m)
  double p = 0.0;           // uniform load (Pa)
};

struct SeriesDeflection {
  double w = 0.0;               // deflection (m), positive in the direction of the load
  double error_estimate = 0.0;  // rigorous bound on |w - exact| (truncation + rounding)
  long long terms = 0;          // series terms summed
  bool converged = false;       // error_estimate <= tol |w| (or w = 0 exactly on the rim)
  std::string method;           // "navier-double-series" or "levy-single-series"
};

// Dispatches on D: the Navier double series for D > 0, Levy's single series for D = 0.
SeriesDeflection series_deflection(const StaticLoadCase& load, double x, double y, double tol);

SeriesDeflection navier_double_series(const StaticLoadCase& load, double x, double y, double tol);
SeriesDeflection membrane_levy_series(const StaticLoadCase& load, double x, double y, double tol);

// The plate under its own weight, p = rho g h (the load of thesis eq. 6.8).
SeriesDeflection self_weight_deflection(const Plate& plate, double x, double y, double tol);

// Dimensionless centre deflection of the a x (aspect a) plate: w D / (p a^4) for a plate (0.00406 for
// the square, eq. 6.21), w T / (p a^2) for a membrane (0.0737, eq. 6.22).
SeriesDeflection centre_coefficient(PlateKind kind, double aspect, double tol);

}  // namespace nvs::plate
