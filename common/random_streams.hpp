// Per-realisation random streams (docs/design.md section 3.3): realisation k of an ensemble draws
// only from the stream derived from (seed, k), so results do not depend on thread count or process
// split. The 64-bit state of mt19937_64 is seeded from a SplitMix64 mix of seed and k (Steele, Lea
// and Flood 2014), which decorrelates neighbouring k.
#pragma once

#include <cstdint>
#include <random>

namespace nvs {

std::mt19937_64 realisation_stream(std::uint64_t seed, std::uint64_t realisation);

// Uniform double in the open interval (0, 1), built from 53 random bits; never 0 or 1, so a slope
// length drawn as L * u is always positive.
double uniform_open01(std::mt19937_64& stream);

// Standard normal deviate by the Box-Muller transform on uniform_open01 draws (portable: the
// standard library's normal_distribution differs between implementations).
double standard_normal(std::mt19937_64& stream);

}  // namespace nvs
