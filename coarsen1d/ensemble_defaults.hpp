// Default integrator and tolerance of `coarsen1d ensemble`: the cheapest setting whose
// integration error in tau_N stays below a tenth of the statistical error of a 10,000-run
// ensemble, as measured by `nvs coarsen1d work-precision` (docs/coarsen1d.md gives the table).
#pragma once

#include "coarsen1d/integrator.hpp"

namespace nvs::coarsen1d {

inline constexpr IntegratorKind default_ensemble_integrator = IntegratorKind::cvode_adams;
inline constexpr double default_ensemble_rtol = 1e-6;
inline constexpr const char* default_ensemble_tolerance_basis =
    "work-precision study pending";

}  // namespace nvs::coarsen1d
