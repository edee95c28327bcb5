#include "chladni_theory/plate_mode.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"
#include "common/units.hpp"
#include "common/validation.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace nvs::chladni {

double PlateMode::omega() const { return 2.0 * std::numbers::pi * f; }

double PlateMode::amplitude() const { return gamma * gravity_acceleration / (omega() * omega()); }

void validate_mode(const PlateMode& mode, std::string_view where) {
  const std::string w(where);
  if (mode.k < 1) throw InputError(w + "--k = " + std::to_string(mode.k) + ": mode numbers start at 1");
  if (mode.l < 1) throw InputError(w + "--l = " + std::to_string(mode.l) + ": mode numbers start at 1");
  require_positive_finite(mode.Lx, w + "--Lx");
  require_positive_finite(mode.Ly, w + "--Ly");
  require_positive_finite(mode.f, w + "--f");
  require_positive_finite(mode.gamma, w + "--gamma");
}

void require_sub_g(const PlateMode& mode, bool override_validity, std::string_view what) {
  if (mode.gamma < 1.0) return;
  const std::string reason = "--gamma = " + format_double(mode.gamma) + ": " + std::string(what) +
                             " assumes Gamma < 1 (thesis section 6.3): at Gamma >= 1 the particles leave the plate "
                             "around the anti-nodes and the cycle-averaged gravity mechanism no longer applies";
  if (!override_validity) throw InputError(reason + " (pass --allow-gamma-above-1 to compute it anyway)");
  std::fprintf(stderr, "nvs: warning: %s; computed anyway because --allow-gamma-above-1 was given\n", reason.c_str());
}

}  // namespace nvs::chladni
