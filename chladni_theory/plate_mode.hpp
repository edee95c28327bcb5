// The resonating plate of thesis chapter 6 (eq. 6.1; docs/design.md section 7.1):
//     z(x, y, t) = a sin(omega t) sin(k pi x / Lx) sin(l pi y / Ly),   Gamma = a omega^2 / g,
// given by its mode, size, frequency f = omega / (2 pi) and dimensionless acceleration Gamma (the
// amplitude follows as a = Gamma g / omega^2). The gravity mechanism of chapter 6 needs Gamma < 1:
// above it particles leave the plate, and every result built on eq. 6.3-6.7 is outside its validity.
#pragma once

#include <string_view>

namespace nvs::chladni {

struct PlateMode {
  int k = 2, l = 2;          // half-wavelengths along x and y
  double Lx = 0.62, Ly = 0.62;
  double f = 50.0;           // Hz
  double gamma = 0.91;       // Gamma = a omega^2 / g

  double omega() const;      // 2 pi f
  double amplitude() const;  // a = Gamma g / omega^2
};

// InputError naming the value unless k, l >= 1 and Lx, Ly, f, Gamma are positive and finite.
void validate_mode(const PlateMode& mode, std::string_view where);

// InputError explaining why, unless Gamma < 1 or the caller explicitly overrides (then a warning
// goes to stderr). `what` names the computation refused.
void require_sub_g(const PlateMode& mode, bool override_validity, std::string_view what);

}  // namespace nvs::chladni
