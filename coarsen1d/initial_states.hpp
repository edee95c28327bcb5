// Drawn initial landscapes (docs/design.md section 4.6, thesis chapter 4, appendix A): N0 heaps with
// every slope length drawn independently, uniform on (0, L/N0) or normal with mean L/(2 N0) and
// relative width sigma, truncated at zero (redrawn until positive). On the ring the l's and the r's
// are rescaled separately to L/2 each so the landscape closes; with walls all lengths together to L.
#pragma once

#include "coarsen1d/landscape.hpp"

#include <cstdint>
#include <random>
#include <string>

namespace nvs::coarsen1d {

enum class InitialDistribution { uniform, normal };

struct InitialStateSpec {
  int heaps = 100;
  InitialDistribution distribution = InitialDistribution::uniform;
  double sigma = 0.2;  // normal only: standard deviation relative to the mean slope length
  double length = 1.0;
};

Landscape draw_initial_landscape(const InitialStateSpec& spec, Boundary boundary, std::mt19937_64& stream);

// Initial landscape of realisation k of an ensemble with the given seed.
Landscape realisation_landscape(const InitialStateSpec& spec, Boundary boundary, std::uint64_t seed, std::uint64_t k);

std::string to_string(InitialDistribution distribution);
InitialDistribution parse_distribution(const std::string& text, const std::string& source);

}  // namespace nvs::coarsen1d
