// Monte-Carlo ensembles of the 1D model for tau_N, the mean lifetime of the N-heap state (thesis
// section 4.5, Fig. 4.8-4.9, 4.14-4.15). Realisation k starts from the landscape drawn from stream
// (seed, k) and records its merge times; a shard I/K computes realisations I, I+K, ... The raw
// records (merge_times.csv, slope_counts.csv, ensemble.json) are what `combine` reads, so the
// statistics of combined shards are computed from exactly the numbers an unsharded run uses.
#pragma once

#include "coarsen1d/initial_states.hpp"
#include "coarsen1d/simulate.hpp"
#include "common/batch_journal.hpp"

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

struct RealisationRecord {
  std::uint64_t index = 0;
  std::vector<double> merge_times;  // time of the k-th merge (N0 - k + 1 -> N0 - k heaps), in order
  std::string failure;              // why the solver stopped early (the realisation is then left out of every statistic)
};

struct EnsembleData {
  EnsembleSpec spec;
  std::vector<RealisationRecord> records;  // sorted by realisation index
  SlopeCounts slope_counts;                // summed over realisations, size N0 + 1
  double wall_time_s = 0.0;                // compute time (summed over shards after combine)
};

// Runs the shard's realisations over threads; results do not depend on the thread count. With a
// journal each finished batch is written as raw records into its folder, and the batches it
// already holds are read instead of run (a resumed run): the result is the same either way.
EnsembleData run_ensemble(const EnsembleSpec& spec, BatchJournal* journal = nullptr);

// The experiment as ensemble.json records it (with its shard), and back.
nlohmann::json ensemble_description(const EnsembleSpec& spec);
EnsembleSpec ensemble_spec(const nlohmann::json& description, const std::string& source);

// Raw records and statistics into `dir` (statistics and figures via ensemble_statistics.hpp).
void write_ensemble_raw(const EnsembleData& data, const std::filesystem::path& dir);
EnsembleData read_ensemble_raw(const std::filesystem::path& dir);

// Merges shard folders; checks that they belong to one experiment and cover every shard once.
EnsembleData combine_shards(const std::vector<std::filesystem::path>& dirs);

}  // namespace nvs::coarsen1d
