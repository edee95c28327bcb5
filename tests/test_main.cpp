// The test runner: Catch2's session, after the program-wide set-up that nvs's own main does too.
// GSL's aborting error handler is switched off first (common/gsl_errors.hpp), so that the tests
// exercise the same error paths as the command line: a GSL failure is a SolverError, not an abort.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "common/gsl_errors.hpp"

int main(int argc, char* argv[]) {
  nvs::switch_off_gsl_error_handler();
  return Catch::Session().run(argc, argv);
}
