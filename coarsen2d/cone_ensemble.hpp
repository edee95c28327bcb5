// Monte-Carlo ensembles of the 2D model for tau_N (thesis section 4.8, Fig. 4.13). Realisation k
// starts from the initial state drawn from stream (seed, k) and records its merge times; a shard I/K
// computes realisations I, I+K, ... The raw records (merge_times.csv: realisation,merges,t_1,...;
// ensemble.json: the experiment) are what `combine` reads, so combined shards give exactly the
// statistics of one unsharded run. Statistics and figures: common/tau_statistics.hpp.
#pragma once

#include "coarsen2d/cone_dynamics.hpp"
#include "coarsen2d/initial_cones.hpp"
#include "common/batch_journal.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace nvs::coarsen2d {

struct EnsembleSpec {
  int runs = 100;
  int heaps = 49;
  Layout layout = Layout::grid;
  ConeModel model;
  RunOptions run;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  int shard_index = 0, shard_count = 1;
  int fit_min = 3, fit_max = 49;
};

struct RealisationRecord {
  std::uint64_t index = 0;
  std::vector<double> merge_times;
  int final_heaps = 0;
  int squeeze_merges = 0;
  std::string failure;  // why the run stopped early (its merges up to then are kept out of tau_N)
};

struct EnsembleData {
  EnsembleSpec spec;
  std::vector<RealisationRecord> records;  // sorted by realisation index
  double wall_time_s = 0.0;                // compute time (summed over shards after combine)
};

// Runs the shard's realisations over threads; results do not depend on the thread count. With a
// journal each finished batch is written as raw records into its folder, and the batches it
// already holds are read instead of run (a resumed run): the result is the same either way.
EnsembleData run_ensemble(const EnsembleSpec& spec, BatchJournal* journal = nullptr);

// The experiment as ensemble.json records it (with its shard), and back.
nlohmann::json ensemble_description(const EnsembleSpec& spec);
EnsembleSpec ensemble_spec(const nlohmann::json& description, const std::filesystem::path& source);

// Raw records into dir; and back (InputError naming the file and line on malformed input).
void write_ensemble_raw(const EnsembleData& data, const std::filesystem::path& dir);
EnsembleData read_ensemble_raw(const std::filesystem::path& dir);

// Merges shard folders; checks that they belong to one experiment and cover every shard once.
EnsembleData combine_shards(const std::vector<std::filesystem::path>& dirs);

// tau_N.csv, tau_N_fit.csv, lifetime_distribution.csv, N_of_t.csv, summary.json and the figures.
nlohmann::json write_ensemble_statistics(const EnsembleData& data, const std::filesystem::path& dir);

}  // namespace nvs::coarsen2d
