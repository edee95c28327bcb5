#include "statistics.hpp"

#include "random_streams.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nvs {

SampleSummary summarize(std::span<const double> values) {
  SampleSummary s;
  s.count = values.size();
  if (values.empty()) return s;
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  if (values.size() < 2) return s;
  double squares = 0.0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  const double n = static_cast<double>(values.size());
  s.stderr_of_mean = std::sqrt(squares / (n - 1.0) / n);
  return s;
}

double ks_distance_to_unit_exponential(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double n = static_cast<double>(values.size());
  double distance = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double model = values[i] > 0.0 ? -std::expm1(-values[i]) : 0.0;
    const double below = static_cast<double>(i) / n;
    const double above = static_cast<double>(i + 1) / n;
    distance = std::max({distance, std::abs(model - below), std::abs(above - model)});
  }
  return distance;
}

double quantile_of_sorted(std::span<const double> sorted, double probability) {
  if (sorted.empty()) throw std::invalid_argument("quantile of an empty sample");
  const double position = probability * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double weight = position - static_cast<double>(below);
  return sorted[below] * (1.0 - weight) + sorted[above] * weight;
}

BootstrapInterval bootstrap_interval(std::size_t count, std::size_t resamples, double confidence,
                                     std::uint64_t seed,
                                     const std::function<double(std::span<const std::size_t>)>& statistic) {
  BootstrapInterval interval;
  if (count == 0 || resamples == 0) return interval;
  std::vector<double> estimates;
  estimates.reserve(resamples);
  std::vector<std::size_t> indices(count);
  for (std::size_t b = 0; b < resamples; ++b) {
    auto stream = realisation_stream(seed, b);
    for (auto& index : indices) {
      index = std::min(count - 1, static_cast<std::size_t>(uniform_open01(stream) * static_cast<double>(count)));
    }
    const double value = statistic(indices);
    if (std::isfinite(value)) estimates.push_back(value);
  }
  if (estimates.empty()) return interval;
  std::sort(estimates.begin(), estimates.end());
  const double tail = 0.5 * (1.0 - confidence);
  interval.lo = quantile_of_sorted(estimates, tail);
  interval.hi = quantile_of_sorted(estimates, 1.0 - tail);
  interval.resamples = estimates.size();
  return interval;
}

}  // namespace nvs
