#include "common/tau_statistics.hpp"

#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/power_law_fit.hpp"
#include "common/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <string>

namespace nvs {

namespace {

constexpr double fit_confidence = 0.95;
constexpr std::size_t bootstrap_resamples = 1000;
constexpr std::uint64_t bootstrap_stream_salt = 0xB0075u;
// <N(t)> grid: 10 points per decade from 1e-10 to 1e4 in units of L^2/C.
constexpr int time_grid_points_per_decade = 10;
constexpr double time_grid_first_decade = -10.0;
constexpr int time_grid_decades = 14;
// tau_N/<tau_N> histogram: bins of 0.1 on [0, 6).
constexpr double lifetime_bin_width = 0.1;
constexpr int lifetime_bins = 60;

struct FitRange {
  int lo, hi;
};

FitRange effective_fit_range(const TauExperiment& experiment) {
  return {std::max(2, experiment.fit_min), std::min(experiment.fit_max, experiment.heaps)};
}

// Fit of tau_N over the range from per-N samples; nullopt if fewer than 3 usable points.
std::optional<PowerLawFit> fit_tau(const std::vector<TauRow>& rows, FitRange range) {
  std::vector<double> x, y, sigma;
  for (const auto& row : rows) {
    if (row.N < range.lo || row.N > range.hi || row.count < 2 || !(row.mean > 0.0) || !(row.stderr_of_mean > 0.0)) continue;
    x.push_back(row.N);
    y.push_back(row.mean);
    sigma.push_back(row.stderr_of_mean);
  }
  if (x.size() < 3) return std::nullopt;
  return fit_power_law(x, y, sigma, fit_confidence);
}

}  // namespace

std::vector<std::vector<double>> lifetimes_by_N(int heaps, const MergeTimes& merge_times) {
  std::vector<std::vector<double>> lifetimes(static_cast<std::size_t>(heaps) + 1);
  for (const auto& times : merge_times) {
    double previous = 0.0;
    for (std::size_t k = 0; k < times.size(); ++k) {
      lifetimes[static_cast<std::size_t>(heaps) - k].push_back(times[k] - previous);
      previous = times[k];
    }
  }
  return lifetimes;
}

std::vector<TauRow> tau_table(const std::vector<std::vector<double>>& lifetimes) {
  std::vector<TauRow> rows;
  for (std::size_t n = 1; n < lifetimes.size(); ++n) {
    if (lifetimes[n].empty()) continue;
    const SampleSummary s = summarize(lifetimes[n]);
    rows.push_back({static_cast<int>(n), s.mean, s.stderr_of_mean, s.count});
  }
  return rows;
}

nlohmann::json write_tau_statistics(const TauExperiment& experiment, const MergeTimes& merge_times,
                                    const std::filesystem::path& dir) {
  const auto lifetimes = lifetimes_by_N(experiment.heaps, merge_times);
  const auto rows = tau_table(lifetimes);

  CsvText tau_csv({"N", "mean_tau", "stderr", "count"});
  for (const auto& row : rows) {
    tau_csv << static_cast<long long>(row.N) << row.mean << row.stderr_of_mean << static_cast<long long>(row.count);
    tau_csv.end_row();
  }
  write_file_atomically(dir / "tau_N.csv", tau_csv.text());

  const FitRange range = effective_fit_range(experiment);
  const auto fit = fit_tau(rows, range);
  CsvText fit_csv({"N", "tau_fit"});
  nlohmann::json summary;
  summary["runs"] = merge_times.size();
  summary["heaps"] = experiment.heaps;
  summary["seed"] = experiment.seed;
  summary["fit_range"] = {range.lo, range.hi};
  if (fit) {
    for (int n = range.lo; n <= range.hi; ++n) {
      fit_csv << static_cast<long long>(n) << fit->prefactor * std::pow(static_cast<double>(n), fit->exponent);
      fit_csv.end_row();
    }
    // Bootstrap over realisations: resample whole realisations (their tau_N are correlated), refit.
    const std::size_t count = merge_times.size();
    const std::size_t levels = static_cast<std::size_t>(range.hi - range.lo + 1);
    std::vector<double> table(count * levels, NAN);  // lifetime of state range.lo + j in realisation r
    for (std::size_t r = 0; r < count; ++r) {
      const auto& times = merge_times[r];
      for (std::size_t k = 0; k < times.size(); ++k) {
        const int n = experiment.heaps - static_cast<int>(k);
        if (n >= range.lo && n <= range.hi) {
          table[r * levels + static_cast<std::size_t>(n - range.lo)] = times[k] - (k > 0 ? times[k - 1] : 0.0);
        }
      }
    }
    const auto interval = bootstrap_interval(
        count, bootstrap_resamples, fit_confidence, experiment.seed ^ bootstrap_stream_salt,
        [&](std::span<const std::size_t> picks) {
          // A level whose picks are all one realisation (drawn more than once) has no spread to
          // measure and drops out of the fit, as a level with one lifetime does: its sample variance
          // would be rounding, ~1e-32, weighting the point by ~1e30 (the exponent's interval then
          // moved with the last bits of one lifetime).
          std::vector<double> sum(levels, 0.0), squares(levels, 0.0), seen(levels, 0.0);
          std::vector<std::size_t> first_pick(levels, count);
          std::vector<bool> spread(levels, false);
          for (std::size_t pick : picks) {
            const double* row = &table[pick * levels];
            for (std::size_t j = 0; j < levels; ++j) {
              if (std::isnan(row[j])) continue;
              sum[j] += row[j];
              squares[j] += row[j] * row[j];
              seen[j] += 1.0;
              if (first_pick[j] == count) first_pick[j] = pick;
              else if (pick != first_pick[j]) spread[j] = true;
            }
          }
          std::vector<TauRow> rows_resampled;
          for (std::size_t j = 0; j < levels; ++j) {
            if (!spread[j]) continue;
            const double mean = sum[j] / seen[j];
            const double variance = std::max(0.0, (squares[j] - seen[j] * mean * mean) / (seen[j] - 1.0));
            rows_resampled.push_back({range.lo + static_cast<int>(j), mean, std::sqrt(variance / seen[j]),
                                      static_cast<std::size_t>(seen[j])});
          }
          const auto refit = fit_tau(rows_resampled, range);
          return refit ? refit->exponent : NAN;
        });
    summary["exponent"] = fit->exponent;
    summary["exponent_ci95"] = {interval.lo, interval.hi};
    summary["exponent_ci95_method"] = "percentile bootstrap over realisations, " + std::to_string(interval.resamples) + " resamples";
    summary["exponent_ci95_weighted_fit"] = {fit->exponent_ci_lo, fit->exponent_ci_hi};
    summary["exponent_stderr_weighted_fit"] = fit->exponent_stderr;
    summary["fit_chi2_per_dof"] = fit->chi2_per_dof;
    summary["fit_points"] = fit->points;
    summary["prefactor"] = fit->prefactor;
  } else {
    summary["exponent"] = nullptr;
    summary["exponent_ci95"] = nullptr;
    summary["exponent_note"] = "fewer than 3 N in the fit range with at least 2 lifetimes each";
  }
  write_file_atomically(dir / "tau_N_fit.csv", fit_csv.text());

  nlohmann::json ks = nlohmann::json::object();
  CsvText distribution({"N", "bin_lo", "bin_hi", "density"});
  for (const auto& row : rows) {
    const auto& sample = lifetimes[static_cast<std::size_t>(row.N)];
    if (sample.size() < 2 || !(row.mean > 0.0)) continue;
    std::vector<double> normalised;
    normalised.reserve(sample.size());
    for (double tau : sample) normalised.push_back(tau / row.mean);
    ks[std::to_string(row.N)] = ks_distance_to_unit_exponential(normalised);
    std::vector<std::size_t> bins(lifetime_bins, 0);
    for (double x : normalised) {
      const auto bin = static_cast<std::size_t>(std::floor(x / lifetime_bin_width));
      if (x >= 0.0 && bin < bins.size()) ++bins[bin];
    }
    for (std::size_t b = 0; b < bins.size(); ++b) {
      distribution << static_cast<long long>(row.N) << static_cast<double>(b) * lifetime_bin_width
                   << static_cast<double>(b + 1) * lifetime_bin_width
                   << static_cast<double>(bins[b]) / (static_cast<double>(sample.size()) * lifetime_bin_width);
      distribution.end_row();
    }
  }
  write_file_atomically(dir / "lifetime_distribution.csv", distribution.text());
  summary["ks_exponential"] = ks;

  const double time_unit = experiment.time_unit;
  CsvText n_of_t({"t", "mean_N"});
  for (int j = 0; j <= time_grid_decades * time_grid_points_per_decade; ++j) {
    const double t = time_unit * std::pow(10.0, time_grid_first_decade + static_cast<double>(j) / time_grid_points_per_decade);
    long long merged = 0;
    for (const auto& times : merge_times) merged += std::upper_bound(times.begin(), times.end(), t) - times.begin();
    const double runs = static_cast<double>(merge_times.size());
    n_of_t << t << (static_cast<double>(experiment.heaps) - static_cast<double>(merged) / runs);
    n_of_t.end_row();
  }
  write_file_atomically(dir / "N_of_t.csv", n_of_t.text());
  return summary;
}

}  // namespace nvs
