// Statistics of a 1D ensemble (SPEC.md section 4): tau_N with standard error and count; the
// exponent of tau_N ~ N^p over a stated N range with a 95 % interval from a bootstrap over
// realisations (the tau_N of one realisation are correlated, so the weighted-fit interval, also
// reported, can be too narrow); the distribution of tau_N/<tau_N> with its Kolmogorov-Smirnov
// distance to the unit exponential; <N(t)> on a logarithmic time grid; slope-length histograms.
#pragma once

#include "coarsen1d/ensemble.hpp"

#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

namespace nvs::coarsen1d {

struct TauRow {
  int N = 0;
  double mean = 0.0;
  double stderr_of_mean = 0.0;
  std::size_t count = 0;
};

// Lifetimes of every N-heap state that ended by a merge, per N (index N), per realisation.
std::vector<std::vector<double>> lifetimes_by_N(const EnsembleData& data);

std::vector<TauRow> tau_table(const std::vector<std::vector<double>>& lifetimes);

// Writes tau_N.csv, tau_N_fit.csv, N_of_t.csv, lifetime_distribution.csv, slope_histograms.csv,
// summary.json, and renders the figures; returns the summary.
nlohmann::json write_ensemble_statistics(const EnsembleData& data, const std::filesystem::path& dir,
                                         const nlohmann::json& tolerance_basis);

}  // namespace nvs::coarsen1d
