// Timing for the C++ benchmarks: seconds per call of a piece of work, repeated until at least
// min_seconds have passed, and a sink that keeps the optimiser from removing the timed work.
#pragma once

#include <chrono>
#include <functional>

namespace nvs::bench {

inline double seconds_per_call(const std::function<void()>& work, double min_seconds) {
  const auto start = std::chrono::steady_clock::now();
  long calls = 0;
  double elapsed = 0.0;
  do {
    work();
    ++calls;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } while (elapsed < min_seconds);
  return elapsed / static_cast<double>(calls);
}

inline volatile double sink = 0.0;

}  // namespace nvs::bench
