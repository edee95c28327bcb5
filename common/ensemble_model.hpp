// What a coarsening model hands the ensemble machinery shared by coarsen1d and coarsen2d (running a
// shard over threads with batches to resume from: ensemble_runner.hpp; its raw records:
// ensemble_folder.hpp; combining shards: combine_shards.hpp). A model is a type M of static members:
//   Data, Spec, Record (EnsembleTypes<Data>)
//                                   its shard's data, an EnsembleRecords<Spec, Record> with the
//                                   model's tallies: sums over the realisations that did not fail
//                                   (coarsen1d's slope-length histograms; none in coarsen2d); its
//                                   experiment, with the fields every ensemble has: runs, seed,
//                                   threads, shard_index, shard_count, fit_min, fit_max (ensemble.json's
//                                   runs, seed, shard and fit_range); and its record of one
//                                   realisation, a RealisationRecord with whole-number fields of its own;
//   progress_label                  what the progress line calls the run;
//   description(spec), spec(json, source)
//                                   the model's part of ensemble.json, and back (json exceptions
//                                   are turned into InputError naming `source`);
//   merge_times_layout(spec)        N0 and the Record fields that merge_times.csv keeps as columns;
//   run_realisation(spec, record, tallies)
//                                   computes realisation record.index into `record`, adding into
//                                   `tallies` (a Data with zero tallies); a SolverError is recorded
//                                   as the realisation's failure, and its tallies are then dropped;
//   zero_tallies(data), add_tallies(data, other), write_tallies(data, dir), read_tallies(data, dir)
//                                   the tallies: sized for data.spec and zero, summed, and their own
//                                   files in a raw-record folder (a model without: WithoutTallies).
#pragma once

#include "common/ensemble_records.hpp"
#include "common/merge_times_file.hpp"

#include <concepts>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace nvs {

// A whole-number field of the model's record that merge_times.csv keeps as a column, 0..max.
template <class Record>
struct RecordColumn {
  std::string name;
  int Record::*field = nullptr;
  int max = 0;
};

template <class Record>
struct MergeTimesLayout {
  int heaps = 0;  // N0
  std::vector<RecordColumn<Record>> columns;
  TimeColumns times = TimeColumns::numbered;
};

// The types of a model whose shard data is D: a base of its model type.
template <class D>
struct EnsembleTypes {
  using Data = D;
  using Spec = decltype(D::spec);
  using Record = typename decltype(D::records)::value_type;
};

template <class M>
concept EnsembleModel = requires(const typename M::Spec& spec, typename M::Record& record, typename M::Data& data,
                                 const typename M::Data& other, const nlohmann::json& description,
                                 const std::filesystem::path& path) {
  requires std::derived_from<typename M::Record, RealisationRecord>;
  requires std::derived_from<typename M::Data, EnsembleRecords<typename M::Spec, typename M::Record>>;
  { spec.runs } -> std::convertible_to<int>;
  { spec.seed } -> std::convertible_to<std::uint64_t>;
  { spec.threads } -> std::convertible_to<unsigned>;
  { spec.shard_index } -> std::convertible_to<int>;
  { spec.shard_count } -> std::convertible_to<int>;
  { spec.fit_min } -> std::convertible_to<int>;
  { spec.fit_max } -> std::convertible_to<int>;
  { M::progress_label } -> std::convertible_to<std::string>;
  { M::description(spec) } -> std::same_as<nlohmann::json>;
  { M::spec(description, path) } -> std::same_as<typename M::Spec>;
  { M::merge_times_layout(spec) } -> std::same_as<MergeTimesLayout<typename M::Record>>;
  M::run_realisation(spec, record, data);
  M::zero_tallies(data);
  M::add_tallies(data, other);
  M::write_tallies(other, path);
  M::read_tallies(data, path);
};

// The tallies of a model that keeps none (coarsen2d): a base of its model type.
struct WithoutTallies {
  template <class Data>
  static void zero_tallies(Data&) {}
  template <class Data>
  static void add_tallies(Data&, const Data&) {}
  template <class Data>
  static void write_tallies(const Data&, const std::filesystem::path&) {}
  template <class Data>
  static void read_tallies(Data&, const std::filesystem::path&) {}
};

}  // namespace nvs
