#include "initial_states.hpp"

#include "common/error.hpp"
#include "common/random_streams.hpp"

namespace nvs::coarsen1d {

namespace {

constexpr int max_normal_redraws = 1000000;

double draw_slope(const InitialStateSpec& spec, std::mt19937_64& stream) {
  const double mean = spec.length / (2.0 * spec.heaps);
  if (spec.distribution == InitialDistribution::uniform) return 2.0 * mean * uniform_open01(stream);
  for (int attempt = 0; attempt < max_normal_redraws; ++attempt) {
    const double value = mean * (1.0 + spec.sigma * standard_normal(stream));
    if (value > 0.0) return value;
  }
  throw InputError("--sigma " + std::to_string(spec.sigma) + ": truncated normal has almost no mass above zero");
}

}  // namespace

Landscape draw_initial_landscape(const InitialStateSpec& spec, Boundary boundary, std::mt19937_64& stream) {
  Landscape landscape;
  for (int i = 0; i < spec.heaps; ++i) {
    landscape.l.push_back(draw_slope(spec, stream));
    landscape.r.push_back(draw_slope(spec, stream));
  }
  double sum_l = 0.0, sum_r = 0.0;
  for (int i = 0; i < spec.heaps; ++i) {
    sum_l += landscape.l[static_cast<std::size_t>(i)];
    sum_r += landscape.r[static_cast<std::size_t>(i)];
  }
  const double scale_l = boundary == Boundary::periodic ? 0.5 * spec.length / sum_l : spec.length / (sum_l + sum_r);
  const double scale_r = boundary == Boundary::periodic ? 0.5 * spec.length / sum_r : scale_l;
  for (auto& l : landscape.l) l *= scale_l;
  for (auto& r : landscape.r) r *= scale_r;
  return landscape;
}

Landscape realisation_landscape(const InitialStateSpec& spec, Boundary boundary, std::uint64_t seed, std::uint64_t k) {
  auto stream = realisation_stream(seed, k);
  return draw_initial_landscape(spec, boundary, stream);
}

std::string to_string(InitialDistribution distribution) {
  return distribution == InitialDistribution::uniform ? "uniform" : "normal";
}

InitialDistribution parse_distribution(const std::string& text, const std::string& source) {
  if (text == "uniform") return InitialDistribution::uniform;
  if (text == "normal") return InitialDistribution::normal;
  throw InputError(source + ": unknown distribution '" + text + "' (expected uniform or normal)");
}

}  // namespace nvs::coarsen1d
