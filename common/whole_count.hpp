// Whether a ratio (a length over a cell size, a time over a time step) is a whole number of at
// least 1 up to a relative tolerance, as the scene checks of grids, gas steps and one-way periods
// need: `count` receives the nearest whole number either way.
#pragma once

#include <cmath>

namespace nvs {

// The relative tolerance the scene checks use: far above the rounding of a ratio of two decimal
// inputs, far below any real mismatch.
inline constexpr double whole_count_tolerance = 1e-9;

inline bool is_whole_count(double ratio, double& count, double tolerance = whole_count_tolerance) {
  count = std::round(ratio);
  return count >= 1.0 && std::abs(ratio - count) <= tolerance * ratio;
}

}  // namespace nvs
