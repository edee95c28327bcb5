#include "random_streams.hpp"

#include <cmath>
#include <numbers>

namespace nvs {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace

std::mt19937_64 realisation_stream(std::uint64_t seed, std::uint64_t realisation) {
  std::seed_seq sequence{splitmix64(seed), splitmix64(seed ^ splitmix64(realisation + 1)),
                         splitmix64(realisation)};
  return std::mt19937_64(sequence);
}

double uniform_open01(std::mt19937_64& stream) {
  constexpr double two_to_minus_53 = 1.0 / 9007199254740992.0;
  for (;;) {
    const double u = static_cast<double>(stream() >> 11) * two_to_minus_53;
    if (u > 0.0) return u;
  }
}

double standard_normal(std::mt19937_64& stream) {
  const double u1 = uniform_open01(stream);
  const double u2 = uniform_open01(stream);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace nvs
