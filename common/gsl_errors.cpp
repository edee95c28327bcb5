// GSL's errors as the project's SolverError: the process-wide switch-off of GSL's aborting
// handler and the status checks (gsl_errors.hpp says why it is done once, in main).
#include "common/gsl_errors.hpp"

#include "common/error.hpp"

#include <gsl/gsl_errno.h>

#include <string>

namespace nvs {

void switch_off_gsl_error_handler() { gsl_set_error_handler_off(); }

void require_gsl_success(int status, std::string_view what) {
  if (status == GSL_SUCCESS) return;
  throw SolverError(std::string(what) + ": GSL: " + gsl_strerror(status));
}

void throw_gsl_allocation_failure(std::string_view what) {
  // GSL's allocators return null for arguments they refuse as well as for lack of memory; with the
  // handler off their reason is not kept, so both are named.
  throw SolverError(std::string(what) + ": GSL returned no object (an argument it refuses, or out of memory)");
}

}  // namespace nvs
