// Monte-Carlo ensembles of the 2D model for tau_N (thesis section 4.8, Fig. 4.13). Realisation k
// starts from the initial state drawn from stream (seed, k) and records its merge times, the heaps
// it ends with and its squeeze merges. The model as the ensemble machinery shared with coarsen1d
// runs it (common/ensemble_model.hpp): nvs::run_ensemble<ConeEnsemble> runs a shard,
// nvs::write_ensemble_raw / read_ensemble_raw keep its raw records (merge_times.csv:
// realisation,final_heaps,squeeze_merges,merges,times...; ensemble.json: the experiment) and
// nvs::combine_shards merges shards, so combined shards give exactly the statistics of one
// unsharded run. Statistics and figures: common/tau_statistics.hpp.
#pragma once

#include "coarsen2d/cone_dynamics.hpp"
#include "coarsen2d/initial_cones.hpp"
#include "common/ensemble_model.hpp"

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

struct RealisationRecord : nvs::RealisationRecord {
  int final_heaps = 0;     // the heaps left when the run ended (0 if it failed)
  int squeeze_merges = 0;  // merges where the heights could no longer hold the materials
};

using EnsembleData = EnsembleRecords<EnsembleSpec, RealisationRecord>;

struct ConeEnsemble : EnsembleTypes<EnsembleData>, WithoutTallies {
  static constexpr const char* progress_label = "coarsen2d ensemble";
  static nlohmann::json description(const EnsembleSpec& spec);
  static EnsembleSpec spec(const nlohmann::json& description, const std::filesystem::path& source);
  static MergeTimesLayout<RealisationRecord> merge_times_layout(const EnsembleSpec& spec);
  static void run_realisation(const EnsembleSpec& spec, RealisationRecord& record, EnsembleData& tallies);
};
static_assert(EnsembleModel<ConeEnsemble>);

// tau_N.csv, tau_N_fit.csv, lifetime_distribution.csv, N_of_t.csv, summary.json and the figures.
nlohmann::json write_ensemble_statistics(const EnsembleData& data, const std::filesystem::path& dir);

}  // namespace nvs::coarsen2d
