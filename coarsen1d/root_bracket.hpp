// Locating a merge inside an accepted step: Brent's method (GSL gsl_root_fsolver_brent) on a
// function that is positive at lo and not positive at hi (the smallest crossing slope as a
// function of the position inside the step). Returns a point where the function is not positive,
// within `width` of the root, so the caller restarts just past the merge, never before it.
#pragma once

#include <gsl/gsl_math.h>

namespace nvs::coarsen1d {

double bracket_root_from_above(gsl_function& function, double lo, double hi, double width);

}  // namespace nvs::coarsen1d
