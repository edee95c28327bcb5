// BrentSolver (brent_solver.hpp): GSL's Brent solver with its statuses checked.
#include "common/brent_solver.hpp"

#include "common/gsl_errors.hpp"

#include <gsl/gsl_errno.h>

#include <utility>

namespace nvs {

BrentSolver::BrentSolver(std::string what)
    : what_(std::move(what)),
      solver_(require_gsl_allocation(gsl_root_fsolver_alloc(gsl_root_fsolver_brent), what_ + ": Brent root solver"),
              &gsl_root_fsolver_free) {}

bool BrentSolver::start(gsl_function& function, double lo, double hi) {
  // GSL_EINVAL is its "endpoints do not straddle y=0"; the caller decides what that means.
  const int status = gsl_root_fsolver_set(solver_.get(), &function, lo, hi);
  if (status == GSL_EINVAL) return false;
  require_gsl_success(status, what_ + ": Brent bracket");
  return true;
}

void BrentSolver::iterate() { require_gsl_success(gsl_root_fsolver_iterate(solver_.get()), what_ + ": Brent iteration"); }

}  // namespace nvs
