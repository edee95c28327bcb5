#include "root_bracket.hpp"

#include "common/error.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

namespace nvs::coarsen1d {

namespace {

constexpr int max_root_iterations = 200;

}  // namespace

double bracket_root_from_above(gsl_function& function, double lo, double hi, double width) {
  if (GSL_FN_EVAL(&function, lo) <= 0.0 || GSL_FN_EVAL(&function, hi) > 0.0) return hi;
  gsl_root_fsolver* solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!solver) throw SolverError("GSL root solver allocation failed");
  double best = hi;
  if (gsl_root_fsolver_set(solver, &function, lo, hi) == GSL_SUCCESS) {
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
