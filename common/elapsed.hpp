// Wall time since a moment, in seconds: what every verb and solver reports as its cost.
#pragma once

#include <chrono>

namespace nvs {

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace nvs
