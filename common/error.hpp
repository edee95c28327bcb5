// Error kinds shared by every module (docs/design.md section 3.5).
//   InputError  -> exit status 2: a value the user gave is invalid; the message names it and its source.
//   SolverError -> exit status 3: a solver could not meet its contract; the message says where and why.
#pragma once

#include <stdexcept>
#include <string>

namespace nvs {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SolverError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int exit_input_error = 2;
inline constexpr int exit_solver_error = 3;

}  // namespace nvs
