// The correction factors F(Re, eps) of eq. 2.8-2.10 (drag_closures.hpp).
#include "dem_reference/coupling/drag_closures.hpp"

#include "common/error.hpp"

#include <cmath>
#include <numbers>

namespace nvs::dem::coupling {

namespace {

// Wen & Yu's and Ergun's branches of eq. 2.9 meet at this porosity.
constexpr double ergun_wen_yu_switch = 0.8;

double schiller_naumann(double re) { return 1.0 + 0.15 * std::pow(re, 0.687); }

double beetstra(double re, double eps) {
  const double phi = 1.0 - eps;
  const double low_re = 10.0 * phi / eps + eps * eps * eps * (1.0 + 1.5 * std::sqrt(phi));
  if (re <= 0.0) return low_re;
  // The powers of Re and of 10 through one logarithm: 10^(3 phi) Re^(-(1 + 4 phi)/2) is one exponential.
  const double log_re = std::log(re);
  const double bracket = (1.0 / eps + 3.0 * eps * phi + 8.4 * std::exp(-0.343 * log_re)) /
                         (1.0 + std::exp(3.0 * phi * std::numbers::ln10 - (1.0 + 4.0 * phi) / 2.0 * log_re));
  return low_re + 0.413 * re / (24.0 * eps) * bracket;  // eq. 2.10
}

}  // namespace

DragClosure drag_closure_named(const std::string& name) {
  if (name == "stokes") return DragClosure::stokes;
  if (name == "schiller-naumann") return DragClosure::schiller_naumann;
  if (name == "ergun-wen-yu") return DragClosure::ergun_wen_yu;
  if (name == "beetstra") return DragClosure::beetstra;
  throw InputError("unknown drag closure '" + name + "' (stokes, schiller-naumann, ergun-wen-yu or beetstra)");
}

std::string closure_name(DragClosure c) {
  switch (c) {
    case DragClosure::stokes: return "stokes";
    case DragClosure::schiller_naumann: return "schiller-naumann";
    case DragClosure::ergun_wen_yu: return "ergun-wen-yu";
    case DragClosure::beetstra: return "beetstra";
  }
  return "";
}

double drag_factor(DragClosure c, double re, double eps) {
  switch (c) {
    case DragClosure::stokes:
      return 1.0;
    case DragClosure::schiller_naumann:
      return schiller_naumann(re);
    case DragClosure::ergun_wen_yu:
      if (eps > ergun_wen_yu_switch) return std::pow(eps, -2.65) * schiller_naumann(re);  // eq. 2.9, Wen & Yu
      return 150.0 / 18.0 * (1.0 - eps) / eps + 1.75 / 18.0 * re / eps;                 // eq. 2.9, Ergun
    case DragClosure::beetstra:
      return beetstra(re, eps);
  }
  return 1.0;
}

}  // namespace nvs::dem::coupling
