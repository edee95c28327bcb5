// Default integrator and tolerance of `coarsen1d ensemble`: the cheapest setting whose
// integration error in tau_N stays below a tenth of the statistical error of a 10,000-run
// ensemble, as measured by `nvs coarsen1d work-precision` (table in docs/coarsen1d.md).
#pragma once

#include "coarsen1d/integrator.hpp"

namespace nvs::coarsen1d {

inline constexpr IntegratorKind default_ensemble_integrator = IntegratorKind::dopri5;
inline constexpr double default_ensemble_rtol = 1e-5;
inline constexpr const char* default_ensemble_tolerance_basis =
    "nvs coarsen1d work-precision (20 realisations, N0 = 100, ring; reference gsl-rk8pd and cvode-adams at rtol 1e-13, "
    "agreeing to 2.2e-10): a tenth of the statistical error of tau_N at 10,000 runs is 5.5e-4 relative; nvs-dopri5 "
    "gives a largest tau_N error over N = 3..50 of 8.6e-5 at rtol 1e-5 (5.5e-4 at 1e-4, too close to the limit to "
    "trust) and is the fastest integrator there (0.42 ms per realisation, single thread)";

}  // namespace nvs::coarsen1d
