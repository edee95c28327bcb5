#include "ensemble_statistics.hpp"

#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/error.hpp"
#include "common/figures.hpp"
#include "common/tau_statistics.hpp"

#include <cmath>
#include <string>

namespace nvs::coarsen1d {

nlohmann::json write_ensemble_statistics(const EnsembleData& data, const std::filesystem::path& dir,
                                         const nlohmann::json& tolerance_basis) {
  const EnsembleSpec& spec = data.spec;
  MergeTimes merge_times;
  merge_times.reserve(data.records.size());
  nlohmann::json failed = nlohmann::json::object();
  for (const auto& record : data.records) {
    if (record.failure.empty()) {
      merge_times.push_back(record.merge_times);
    } else {
      failed[std::to_string(record.index)] = record.failure;
    }
  }
  const TauExperiment experiment{spec.initial.heaps, spec.seed, spec.fit_min, spec.fit_max,
                                 spec.initial.length * spec.initial.length / spec.params.C};
  nlohmann::json summary = write_tau_statistics(experiment, merge_times, dir);

  CsvText histograms({"N", "bin_lo", "bin_hi", "count", "density"});
  std::uint64_t overflow = 0;
  for (std::size_t n = 1; n < data.slope_counts.size(); ++n) {
    std::uint64_t total = 0;
    for (auto c : data.slope_counts[n]) total += c;
    if (total == 0) continue;
    overflow += data.slope_counts[n][slope_bins];
    for (std::size_t b = 0; b < slope_bins; ++b) {
      const auto c = data.slope_counts[n][b];
      histograms << static_cast<long long>(n) << static_cast<double>(b) * slope_bin_width
                 << static_cast<double>(b + 1) * slope_bin_width << static_cast<long long>(c)
                 << static_cast<double>(c) / (static_cast<double>(total) * slope_bin_width);
      histograms.end_row();
    }
  }
  write_file_atomically(dir / "slope_histograms.csv", histograms.text());
  summary["slope_histogram_overflow"] = overflow;
  summary["slope_histogram_bins"] = "s = l N / L, 48 bins of width 0.025 on [0, 1.2), overflow counted separately";

  summary["bc"] = to_string(spec.params.boundary);
  summary["dist"] = to_string(spec.initial.distribution);
  if (spec.initial.distribution == InitialDistribution::normal) summary["sigma"] = spec.initial.sigma;
  summary["model"] = to_string(spec.run.model);
  summary["integrator"] = to_string(spec.run.integrator);
  summary["rtol"] = spec.run.rtol;
  summary["tolerance_basis"] = tolerance_basis;
  summary["C"] = spec.params.C;
  summary["L"] = spec.initial.length;
  summary["units"] = "dimensionless: C = 1, L = 1; times in L^2/C";
  summary["failed_realisations"] = failed;  // left out of every statistic above
  summary["wall_time_s"] = data.wall_time_s;
  write_json_atomically(dir / "summary.json", summary);
  render_figures("coarsen1d_ensemble", dir);
  return summary;
}

}  // namespace nvs::coarsen1d
