// GSL's Brent root solver (gsl_root_fsolver_brent) behind one small class: allocated and freed with
// the object, every call's status checked (gsl_errors.hpp), so that a GSL failure becomes a
// SolverError naming what was being solved. The callers keep their own stopping rules: the merge
// location of coarsen1d (root_bracket.hpp) wants a point on the far side of the root, the plate's
// in-air frequency (natural_frequency.hpp) the root to a relative tolerance.
#pragma once

#include <gsl/gsl_math.h>
#include <gsl/gsl_roots.h>

#include <memory>
#include <string>

namespace nvs {

class BrentSolver {
 public:
  explicit BrentSolver(std::string what);
  // Starts on [lo, hi]; false, with nothing started, when f(lo) and f(hi) do not have opposite signs.
  bool start(gsl_function& function, double lo, double hi);
  void iterate();
  double lower() const { return gsl_root_fsolver_x_lower(solver_.get()); }
  double upper() const { return gsl_root_fsolver_x_upper(solver_.get()); }
  double root() const { return gsl_root_fsolver_root(solver_.get()); }
  const std::string& what() const { return what_; }

 private:
  std::string what_;
  std::unique_ptr<gsl_root_fsolver, decltype(&gsl_root_fsolver_free)> solver_;
};

}  // namespace nvs
