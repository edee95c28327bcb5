// GSL's failures as the project's SolverError (common/gsl_errors.hpp), through the project's own
// GSL code paths: a quadrature GSL refuses (the Chladni cycle average at zero tolerance) and a
// Brent search that meets a non-finite function value (the merge location of coarsen1d's GSL
// stepper, where a failed trial step gives -infinity). Each must come back as a SolverError naming
// what failed and GSL's reason (gsl_strerror). With GSL's default handler left in place each call
// would abort the test runner instead, so these tests fail unless tests/test_main.cpp, like nvs's
// main, switched that handler off.
#include "chladni_theory/averaged_acceleration.hpp"
#include "coarsen1d/root_bracket.hpp"
#include "common/error.hpp"

#include <catch2/catch.hpp>
#include <gsl/gsl_errno.h>

#include <limits>
#include <string>

namespace {

// The message of the SolverError that `call` throws; the test fails if it throws nothing else.
template <class Call>
std::string solver_error_of(Call call) {
  try {
    call();
  } catch (const nvs::SolverError& e) {
    return e.what();
  }
  FAIL("no SolverError thrown");
  return {};
}

}  // namespace

TEST_CASE("GSL errors: a quadrature GSL refuses is a SolverError with GSL's reason", "[common][gsl]") {
  // Zero relative tolerance makes the absolute one zero as well, which gsl_integration_qag refuses
  // (GSL_EBADTOL) before it evaluates anything.
  const nvs::chladni::PlateMode mode;
  const std::string message =
      solver_error_of([&] { nvs::chladni::numerically_averaged_acceleration(mode, 0.1, 0.2, 0.0); });
  CHECK(message == std::string("cycle average of eq. 6.5: quadrature of a_x over one period: GSL: ") +
                       gsl_strerror(GSL_EBADTOL));
}

TEST_CASE("GSL errors: a non-finite value in coarsen1d's merge search is a SolverError with GSL's reason",
          "[coarsen1d][gsl]") {
  // Positive at the start of the step, negative at its end, -infinity between: Brent's first
  // iteration evaluates inside and GSL reports GSL_EBADFUNC.
  double (*function)(double, void*) = [](double x, void*) {
    if (x == 0.0) return 1.0;
    if (x == 1.0) return -1.0;
    return -std::numeric_limits<double>::infinity();
  };
  gsl_function f{function, nullptr};
  const std::string message = solver_error_of([&] { nvs::coarsen1d::bracket_root_from_above(f, 0.0, 1.0, 1e-12); });
  CHECK(message == std::string("merge location: Brent iteration: GSL: ") + gsl_strerror(GSL_EBADFUNC));
}
