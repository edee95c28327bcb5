// Sample statistics for Monte-Carlo ensembles: mean with its standard error, percentile bootstrap
// intervals, and the Kolmogorov-Smirnov distance of a sample to the unit exponential distribution
// (the thesis's claim for tau_N / <tau_N>, Fig. 4.9).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace nvs {

struct SampleSummary {
  double mean = 0.0;
  double stderr_of_mean = 0.0;  // s / sqrt(n) with the unbiased s; 0 for n < 2
  std::size_t count = 0;
};

// Sums in the order given, so the same values in the same order give bit-identical results.
SampleSummary summarize(std::span<const double> values);

// sup_x |F_n(x) - (1 - exp(-x))| for values already normalised by their mean.
double ks_distance_to_unit_exponential(std::vector<double> normalised_values);

struct BootstrapInterval {
  double lo = 0.0;
  double hi = 0.0;
  std::size_t resamples = 0;
};

// Percentile bootstrap of a statistic over `count` independent units (e.g. realisations):
// statistic(indices) is called with `count` indices drawn with replacement. Deterministic for a
// given seed. Resamples for which the statistic is not finite are skipped and not counted.
BootstrapInterval bootstrap_interval(std::size_t count, std::size_t resamples, double confidence,
                                     std::uint64_t seed,
                                     const std::function<double(std::span<const std::size_t>)>& statistic);

// Quantile of sorted data by linear interpolation between order statistics.
double quantile_of_sorted(std::span<const double> sorted, double probability);

}  // namespace nvs
