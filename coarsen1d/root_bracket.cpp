// Brent's method for bracket_root_from_above (root_bracket.hpp). GSL's failures (a function value
// that is not finite, an iteration that cannot go on) are SolverErrors, not a point taken on trust;
// a function exactly zero at hi, or one that no longer straddles zero when GSL evaluates its ends
// again, has hi returned as it is.
#include "root_bracket.hpp"

#include "common/brent_solver.hpp"

namespace nvs::coarsen1d {

namespace {

constexpr int max_root_iterations = 200;

}  // namespace

double bracket_root_from_above(gsl_function& function, double lo, double hi, double width) {
  // Brent's method needs a strict change of sign: at a function exactly zero at hi the root is hi.
  if (GSL_FN_EVAL(&function, lo) <= 0.0 || GSL_FN_EVAL(&function, hi) >= 0.0) return hi;
  BrentSolver solver("merge location");
  // A function whose values at lo and hi change when evaluated again (the area model solves its
  // heights by Newton's method from the last ones) may no longer straddle zero: then hi is kept.
  if (!solver.start(function, lo, hi)) return hi;
  double best = hi;
  for (int iteration = 0; iteration < max_root_iterations; ++iteration) {
    solver.iterate();
    const double lower = solver.lower();
    const double upper = solver.upper();
    if (GSL_FN_EVAL(&function, upper) <= 0.0) best = upper;
    if (upper - lower <= width && best == upper) break;
  }
  return best;
}

}  // namespace nvs::coarsen1d
