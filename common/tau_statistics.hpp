// Statistics of an ensemble of coarsening runs (thesis sections 4.5-4.6 and 4.8), shared by the 1D
// and 2D models: from the merge times of each realisation, tau_N (the mean lifetime of the N-heap
// state) with standard error and count; the exponent of tau_N ~ N^p over a stated N range with a
// 95 % interval from a bootstrap over realisations (the tau_N of one realisation are correlated, so
// the weighted-fit interval, also reported, can be too narrow); the distribution of tau_N/<tau_N>
// with its Kolmogorov-Smirnov distance to the unit exponential; <N(t)> on a logarithmic time grid.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

namespace nvs {

struct TauExperiment {
  int heaps = 0;             // N0
  std::uint64_t seed = 1;    // of the ensemble; seeds the bootstrap's own stream
  int fit_min = 3, fit_max = 50;
  double time_unit = 1.0;    // the model's time scale (L^2 / C); <N(t)> spans 1e-10 ... 1e4 of it
};

struct TauRow {
  int N = 0;
  double mean = 0.0;
  double stderr_of_mean = 0.0;
  std::size_t count = 0;
};

// merge_times[r]: the times of realisation r's merges in order (N0 -> N0 - 1, ...).
using MergeTimes = std::vector<std::vector<double>>;

// Lifetimes of every N-heap state that ended by a merge, per N (index N).
std::vector<std::vector<double>> lifetimes_by_N(int heaps, const MergeTimes& merge_times);

std::vector<TauRow> tau_table(const std::vector<std::vector<double>>& lifetimes);

// Writes tau_N.csv (N,mean_tau,stderr,count), tau_N_fit.csv, lifetime_distribution.csv and
// N_of_t.csv into dir; returns the summary's statistical fields (runs, heaps, seed, fit range,
// exponent and its intervals, fit quality, KS distances).
nlohmann::json write_tau_statistics(const TauExperiment& experiment, const MergeTimes& merge_times,
                                    const std::filesystem::path& dir);

}  // namespace nvs
