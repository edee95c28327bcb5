// Checks of input values shared by every module: an InputError (exit status 2) naming the value,
// as `name = value: reason`, with `name` saying where it came from (an option, a file and line).
#pragma once

#include "common/error.hpp"
#include "common/number_format.hpp"

#include <cmath>
#include <string>
#include <string_view>

namespace nvs {

inline void require_positive_finite(double value, std::string_view name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InputError(std::string(name) + " = " + format_double(value) + ": must be positive and finite");
  }
}

}  // namespace nvs
