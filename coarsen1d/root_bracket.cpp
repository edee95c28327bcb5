#include "root_bracket.hpp"

#include "common/error.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

namespace nvs::coarsen1d {

namespace {

constexpr int max_root_iterations = 200;

}  // namespace

double bracket_root_from_above(gsl_function& function, double lo, double hi, double width) {
  // A function exactly zero at hi has its root there; Brent's method needs a strict change of sign
  // (GSL's default handler aborts the process on "endpoints do not straddle y=0", as the area
  // model's ensembles did), so that end is returned as it is.
  if (GSL_FN_EVAL(&function, lo) <= 0.0 || GSL_FN_EVAL(&function, hi) >= 0.0) return hi;
  gsl_root_fsolver* solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!solver) throw SolverError("GSL root solver allocation failed");
  double best = hi;
  // A function whose values at lo and hi change when evaluated again (the area model solves its heights
  // by Newton's method from the last ones) may no longer straddle zero here: then hi is kept.
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  const int set = gsl_root_fsolver_set(solver, &function, lo, hi);
  gsl_set_error_handler(previous);
  if (set == GSL_SUCCESS) {
    for (int iteration = 0; iteration < max_root_iterations; ++iteration) {
      if (gsl_root_fsolver_iterate(solver) != GSL_SUCCESS) break;
      const double lower = gsl_root_fsolver_x_lower(solver);
      const double upper = gsl_root_fsolver_x_upper(solver);
      if (GSL_FN_EVAL(&function, upper) <= 0.0) best = upper;
      if (upper - lower <= width && best == upper) break;
    }
  }
  gsl_root_fsolver_free(solver);
  return best;
}

}  // namespace nvs::coarsen1d
