// GSL's errors as the project's SolverError (exit status 3, with GSL's reason).
// GSL's default error handler prints a line and calls abort(): nvs would die of a signal, with no
// exit 3 and no word of what was being computed, and the status check after the call would never
// run. The handler is a process-wide global that GSL reads without a lock, so it is switched off
// once, at the start of main (cli/main.cpp, tests/test_main.cpp), before any thread exists, not
// switched off and restored around single calls (which races with other threads' GSL calls).
// With it off every GSL function returns its status, and every call's status goes through
// require_gsl_success (or, for an allocation, require_gsl_allocation).
#pragma once

#include <string_view>

namespace nvs {

// For the start of main: from here on GSL reports errors only through return values.
void switch_off_gsl_error_handler();

// Throws SolverError "<what>: GSL: <gsl_strerror(status)>" unless status is GSL_SUCCESS.
void require_gsl_success(int status, std::string_view what);

[[noreturn]] void throw_gsl_allocation_failure(std::string_view what);

// Returns what GSL's allocator gave; throws SolverError "<what>: GSL returned no object ..." when
// that is null.
template <class T>
T* require_gsl_allocation(T* allocated, std::string_view what) {
  if (allocated == nullptr) throw_gsl_allocation_failure(what);
  return allocated;
}

}  // namespace nvs
