// The raw records of an ensemble (or of one shard, or one batch of it) in a folder, which `combine`
// and `--resume` read back, so that their statistics come from exactly the numbers of one unsharded
// run: ensemble.json (the experiment: the model's description with the keys every ensemble has,
// runs, seed, shard and fit_range; wall_time_s; and failures, why each failed realisation
// stopped), merge_times.csv (merge_times_file.hpp) and the model's tally files. For either model M
// (ensemble_model.hpp).
#pragma once

#include "common/atomic_file.hpp"
#include "common/ensemble_model.hpp"
#include "common/error.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace nvs {

// The experiment as ensemble.json records it (with its shard), and back (InputError naming `source`
// when a key is missing or of the wrong type, or the runs or shard are out of range).
template <EnsembleModel M>
nlohmann::json ensemble_description(const typename M::Spec& spec) {
  nlohmann::json description = M::description(spec);
  description["runs"] = spec.runs;
  description["seed"] = spec.seed;
  description["shard"] = {spec.shard_index, spec.shard_count};
  description["fit_range"] = {spec.fit_min, spec.fit_max};
  return description;
}

template <EnsembleModel M>
typename M::Spec ensemble_spec(const nlohmann::json& description, const std::filesystem::path& source) {
  try {
    typename M::Spec spec = M::spec(description, source);
    spec.runs = description.at("runs").get<int>();
    spec.seed = description.at("seed").get<std::uint64_t>();
    spec.shard_index = description.at("shard").at(0).get<int>();
    spec.shard_count = description.at("shard").at(1).get<int>();
    spec.fit_min = description.at("fit_range").at(0).get<int>();
    spec.fit_max = description.at("fit_range").at(1).get<int>();
    if (spec.runs < 1 || spec.shard_count < 1 || spec.shard_index < 0 || spec.shard_index >= spec.shard_count) {
      throw InputError(source.string() + ": runs = " + std::to_string(spec.runs) + ", shard " + std::to_string(spec.shard_index) + "/" +
                       std::to_string(spec.shard_count) + ": need at least 1 run and a shard I/K with 0 <= I < K");
    }
    return spec;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source.string() + ": not an ensemble description (" + e.what() + ")");
  }
}

// The data of `spec` before any realisation: no records, zero tallies.
template <EnsembleModel M>
typename M::Data empty_ensemble(const typename M::Spec& spec) {
  typename M::Data data;
  data.spec = spec;
  M::zero_tallies(data);
  return data;
}

// What merge_times.csv of `spec` holds.
template <EnsembleModel M>
MergeTimesFormat merge_times_format(const MergeTimesLayout<typename M::Record>& layout, const typename M::Spec& spec) {
  MergeTimesFormat format{layout.heaps, {}, layout.times, spec.runs, spec.shard_index, spec.shard_count};
  for (const auto& column : layout.columns) format.columns.push_back({column.name, column.max});
  return format;
}

// DIR/ensemble.json, parsed (InputError naming it when it is missing or not JSON).
nlohmann::json read_ensemble_json(const std::filesystem::path& dir);
// Its failures, realisation -> why it stopped (InputError naming `file` for a key that is not a
// whole number or a reason that is not a string).
std::map<std::uint64_t, std::string> failures_of(const nlohmann::json& description, const std::filesystem::path& file);

template <EnsembleModel M>
void write_ensemble_raw(const typename M::Data& data, const std::filesystem::path& dir) {
  const auto layout = M::merge_times_layout(data.spec);
  MergeTimesText merges(merge_times_format<M>(layout, data.spec));
  std::vector<int> columns(layout.columns.size());
  nlohmann::json failures = nlohmann::json::object();
  for (const auto& record : data.records) {
    for (std::size_t c = 0; c < columns.size(); ++c) columns[c] = record.*(layout.columns[c].field);
    merges.add(record.index, columns, record.merge_times);
    if (!record.failure.empty()) failures[std::to_string(record.index)] = record.failure;
  }
  write_file_atomically(dir / "merge_times.csv", merges.text());
  M::write_tallies(data, dir);
  nlohmann::json description = ensemble_description<M>(data.spec);
  description["wall_time_s"] = data.wall_time_s;
  description["failures"] = failures;
  write_json_atomically(dir / "ensemble.json", description);
}

// InputError naming the file (and line) of anything malformed, and ensemble.json when a failure
// names a realisation that merge_times.csv does not hold.
template <EnsembleModel M>
typename M::Data read_ensemble_raw(const std::filesystem::path& dir) {
  const auto description_file = dir / "ensemble.json";
  const nlohmann::json description = read_ensemble_json(dir);
  typename M::Data data = empty_ensemble<M>(ensemble_spec<M>(description, description_file));
  data.wall_time_s = description.value("wall_time_s", 0.0);
  const auto layout = M::merge_times_layout(data.spec);
  for (auto& row : read_merge_times(dir / "merge_times.csv", merge_times_format<M>(layout, data.spec))) {
    typename M::Record record;
    record.index = row.realisation;
    record.merge_times = std::move(row.merge_times);
    for (std::size_t c = 0; c < layout.columns.size(); ++c) record.*(layout.columns[c].field) = row.columns[c];
    data.records.push_back(std::move(record));
  }
  for (auto& [index, reason] : failures_of(description, description_file)) {
    const auto record = std::lower_bound(data.records.begin(), data.records.end(), index,
                                         [](const RealisationRecord& r, std::uint64_t k) { return r.index < k; });
    if (record == data.records.end() || record->index != index) {
      throw InputError(description_file.string() + ": failures: realisation " + std::to_string(index) +
                       " has no record in merge_times.csv");
    }
    record->failure = std::move(reason);
  }
  M::read_tallies(data, dir);
  return data;
}

}  // namespace nvs
