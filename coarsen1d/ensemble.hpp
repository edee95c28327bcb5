// Monte-Carlo ensembles of the 1D model for tau_N, the mean lifetime of the N-heap state (thesis
// section 4.5, Fig. 4.8-4.9, 4.14-4.15). Realisation k starts from the landscape drawn from stream
// (seed, k) and records its merge times, and the slope lengths after each merge are tallied. The
// model as the ensemble machinery shared with coarsen2d runs it (common/ensemble_model.hpp):
// nvs::run_ensemble<LandscapeEnsemble> runs a shard, nvs::write_ensemble_raw / read_ensemble_raw
// keep its raw records (merge_times.csv, ensemble.json and the 1D model's own slope_counts.csv) and
// nvs::combine_shards merges shards, so the statistics of combined shards are computed from exactly
// the numbers an unsharded run uses.
#pragma once

#include "coarsen1d/initial_states.hpp"
#include "coarsen1d/simulate.hpp"
#include "common/ensemble_model.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace nvs::coarsen1d {

struct EnsembleSpec {
  int runs = 10000;
  InitialStateSpec initial;
  ModelParams params;
  RunOptions run;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  int shard_index = 0;
  int shard_count = 1;
  int fit_min = 3;
  int fit_max = 50;
};

// Slope-length histogram after each merge: normalised length s = l N / L (mean 1/2, the thesis's
// "normalised slope length of 1/2" for the last heap), 48 bins of width 0.025 on [0, 1.2) and one
// overflow bin.
inline constexpr int slope_bins = 48;
inline constexpr double slope_bin_width = 0.025;
using SlopeCounts = std::vector<std::array<std::uint64_t, slope_bins + 1>>;  // indexed by N

using RealisationRecord = nvs::RealisationRecord;

struct EnsembleData : EnsembleRecords<EnsembleSpec, RealisationRecord> {
  SlopeCounts slope_counts;  // summed over realisations, size N0 + 1
};

struct LandscapeEnsemble : EnsembleTypes<EnsembleData> {
  static constexpr const char* progress_label = "coarsen1d ensemble";
  static nlohmann::json description(const EnsembleSpec& spec);
  static EnsembleSpec spec(const nlohmann::json& description, const std::filesystem::path& source);
  static MergeTimesLayout<RealisationRecord> merge_times_layout(const EnsembleSpec& spec);
  static void run_realisation(const EnsembleSpec& spec, RealisationRecord& record, EnsembleData& tallies);
  // The tallies: the slope counts, in slope_counts.csv (N,bin,count).
  static void zero_tallies(EnsembleData& data);
  static void add_tallies(EnsembleData& into, const EnsembleData& from);
  static void write_tallies(const EnsembleData& data, const std::filesystem::path& dir);
  static void read_tallies(EnsembleData& data, const std::filesystem::path& dir);
};
static_assert(EnsembleModel<LandscapeEnsemble>);

}  // namespace nvs::coarsen1d
