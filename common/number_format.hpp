// Shortest round-trip decimal text for doubles, so that a value written to CSV and read back is the
// same double, and output is identical for identical values on any platform with IEEE doubles.
#pragma once

#include <string>

namespace nvs {

std::string format_double(double value);

}  // namespace nvs
