#include "coarsen2d/cone_ensemble.hpp"

#include "common/atomic_file.hpp"
#include "common/ensemble_shards.hpp"
#include "common/error.hpp"
#include "common/figures.hpp"
#include "common/number_format.hpp"
#include "common/progress.hpp"
#include "common/tau_statistics.hpp"
#include "common/thread_pool.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <fstream>
#include <sstream>

namespace nvs::coarsen2d {

namespace {

nlohmann::json spec_json(const EnsembleSpec& s) {
  return {{"runs", s.runs}, {"heaps", s.heaps}, {"layout", to_string(s.layout)}, {"seed", s.seed},
          {"shard", {s.shard_index, s.shard_count}}, {"fit_range", {s.fit_min, s.fit_max}}, {"L", s.model.L},
          {"bc", to_string(s.model.bc)}, {"tan_alpha", s.model.tan_alpha}, {"C", s.model.C}, {"rtol", s.run.rtol},
          {"heights", to_string(s.run.heights)}, {"merge_distance", s.run.merge_distance}};
}

EnsembleSpec spec_from_json(const nlohmann::json& j, const std::filesystem::path& file) {
  try {
    EnsembleSpec s;
    s.runs = j.at("runs").get<int>();
    s.heaps = j.at("heaps").get<int>();
    s.layout = parse_layout(j.at("layout").get<std::string>(), file.string() + ": layout");
    s.seed = j.at("seed").get<std::uint64_t>();
    s.shard_index = j.at("shard").at(0).get<int>();
    s.shard_count = j.at("shard").at(1).get<int>();
    s.fit_min = j.at("fit_range").at(0).get<int>();
    s.fit_max = j.at("fit_range").at(1).get<int>();
    s.model.L = j.at("L").get<double>();
    s.model.bc = parse_box_boundary(j.at("bc").get<std::string>(), file.string() + ": bc");
    s.model.tan_alpha = j.at("tan_alpha").get<double>();
    s.model.C = j.at("C").get<double>();
    s.run.rtol = j.at("rtol").get<double>();
    s.run.heights = parse_height_method(j.at("heights").get<std::string>(), file.string() + ": heights");
    s.run.merge_distance = j.at("merge_distance").get<double>();
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not an ensemble description (" + e.what() + ")");
  }
}

}  // namespace

EnsembleData run_ensemble(const EnsembleSpec& spec, BatchJournal* journal) {
  const auto start = std::chrono::steady_clock::now();
  EnsembleData data;
  data.spec = spec;
  for (std::uint64_t k : shard_realisations(spec.runs, spec.shard_index, spec.shard_count)) data.records.push_back({k, {}, 0, 0, ""});
  // The slots still to run; a journal's finished batches are read back instead.
  std::vector<std::size_t> to_run;
  if (journal) {
    to_run = journal->slots_to_run(read_ensemble_raw, [](const EnsembleData& d) { return ensemble_description(d.spec); },
                                   [&](std::size_t b, EnsembleData& batch) {
                                     for (std::size_t slot = journal->first_slot(b); slot < journal->end_slot(b); ++slot) {
                                       data.records[slot] = std::move(batch.records[slot - journal->first_slot(b)]);
                                     }
                                   });
  } else {
    for (std::size_t slot = 0; slot < data.records.size(); ++slot) to_run.push_back(slot);
  }
  Progress progress("coarsen2d ensemble", to_run.size());
  parallel_for(to_run.size(), resolve_thread_count(spec.threads), [&](std::size_t job, unsigned) {
    const std::size_t slot = to_run[job];
    RealisationRecord& record = data.records[slot];
    const auto cones = initial_cones(spec.heaps, spec.layout, spec.seed, record.index, spec.model);
    try {
      const RunResult result = simulate_cones(cones, spec.model, spec.run);
      for (const auto& e : result.events) record.merge_times.push_back(e.time);
      record.final_heaps = static_cast<int>(result.final_heaps.size());
      record.squeeze_merges = result.squeeze_merges;
    } catch (const SolverError& e) {
      record.failure = e.what();
    }
    progress.advance();
    if (!journal || !journal->finish_slot(slot)) return;
    const std::size_t b = journal->batch_of(slot);
    EnsembleData batch;
    batch.spec = spec;
    batch.records.assign(data.records.begin() + static_cast<std::ptrdiff_t>(journal->first_slot(b)),
                         data.records.begin() + static_cast<std::ptrdiff_t>(journal->end_slot(b)));
    journal->write_batch(b, [&](const std::filesystem::path& folder) { write_ensemble_raw(batch, folder); });
  });
  data.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return data;
}

nlohmann::json ensemble_description(const EnsembleSpec& spec) { return spec_json(spec); }

EnsembleSpec ensemble_spec(const nlohmann::json& description, const std::filesystem::path& source) {
  return spec_from_json(description, source);
}

void write_ensemble_raw(const EnsembleData& data, const std::filesystem::path& dir) {
  std::ostringstream merges;
  merges << "realisation,final_heaps,squeeze_merges,merges,times...\n";
  for (const auto& record : data.records) {
    merges << record.index << ',' << record.final_heaps << ',' << record.squeeze_merges << ',' << record.merge_times.size();
    for (double t : record.merge_times) merges << ',' << format_double(t);
    merges << '\n';
  }
  write_file_atomically(dir / "merge_times.csv", merges.str());
  nlohmann::json failures = nlohmann::json::object();
  for (const auto& record : data.records) {
    if (!record.failure.empty()) failures[std::to_string(record.index)] = record.failure;
  }
  nlohmann::json description = spec_json(data.spec);
  description["wall_time_s"] = data.wall_time_s;
  description["failures"] = failures;
  write_json_atomically(dir / "ensemble.json", description);
}

EnsembleData read_ensemble_raw(const std::filesystem::path& dir) {
  const auto description_path = dir / "ensemble.json";
  std::ifstream description_in(description_path);
  if (!description_in) throw InputError(description_path.string() + ": cannot read (not an ensemble folder?)");
  nlohmann::json description;
  try {
    description_in >> description;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(description_path.string() + ": malformed JSON (" + e.what() + ")");
  }
  EnsembleData data;
  data.spec = spec_from_json(description, description_path);
  data.wall_time_s = description.value("wall_time_s", 0.0);
  const nlohmann::json failures = description.value("failures", nlohmann::json::object());
  const auto merges_path = dir / "merge_times.csv";
  std::ifstream in(merges_path);
  if (!in) throw InputError(merges_path.string() + ": cannot read");
  std::string line;
  std::getline(in, line);
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<double> fields;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      double value = 0.0;
      const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
      if (ec != std::errc() || end != cell.data() + cell.size()) {
        throw InputError(merges_path.string() + ":" + std::to_string(number) + ": '" + cell + "' is not a number");
      }
      fields.push_back(value);
    }
    if (fields.size() < 4 || fields.size() != 4 + static_cast<std::size_t>(fields[3])) {
      throw InputError(merges_path.string() + ":" + std::to_string(number) +
                       ": expected realisation,final_heaps,squeeze_merges,merges,times");
    }
    RealisationRecord record{static_cast<std::uint64_t>(fields[0]), {fields.begin() + 4, fields.end()},
                             static_cast<int>(fields[1]), static_cast<int>(fields[2]), ""};
    const auto failure = failures.find(std::to_string(record.index));
    if (failure != failures.end()) record.failure = failure->get<std::string>();
    data.records.push_back(std::move(record));
  }
  return data;
}

EnsembleData combine_shards(const std::vector<std::filesystem::path>& dirs) {
  EnsembleData combined;
  ShardCheck check;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    EnsembleData shard = read_ensemble_raw(dirs[i]);
    check.add(dirs[i], ensemble_description(shard.spec));
    if (i == 0) combined.spec = shard.spec;
    for (auto& record : shard.records) combined.records.push_back(std::move(record));
    combined.wall_time_s += shard.wall_time_s;
  }
  check.require_complete();
  std::sort(combined.records.begin(), combined.records.end(),
            [](const RealisationRecord& a, const RealisationRecord& b) { return a.index < b.index; });
  combined.spec.shard_index = 0;
  combined.spec.shard_count = 1;
  return combined;
}

nlohmann::json write_ensemble_statistics(const EnsembleData& data, const std::filesystem::path& dir) {
  const EnsembleSpec& spec = data.spec;
  MergeTimes merge_times;
  std::vector<int> final_counts;
  int squeezes = 0;
  nlohmann::json failed = nlohmann::json::object();
  for (const auto& record : data.records) {
    if (!record.failure.empty()) {
      failed[std::to_string(record.index)] = record.failure;
      continue;
    }
    merge_times.push_back(record.merge_times);
    final_counts.push_back(record.final_heaps);
    squeezes += record.squeeze_merges;
  }
  const TauExperiment experiment{spec.heaps, spec.seed, spec.fit_min, spec.fit_max,
                                 spec.model.L * spec.model.L / spec.model.C};
  nlohmann::json summary = write_tau_statistics(experiment, merge_times, dir);
  summary["layout"] = to_string(spec.layout);
  summary["bc"] = to_string(spec.model.bc);
  summary["tan_alpha"] = spec.model.tan_alpha;
  summary["C"] = spec.model.C;
  summary["L"] = spec.model.L;
  summary["integrator"] = "cvode-adams";
  summary["rtol"] = spec.run.rtol;
  summary["heights"] = to_string(spec.run.heights);
  summary["merge_distance"] = spec.run.merge_distance;
  summary["final_heaps"] = final_counts;
  summary["squeeze_merges"] = squeezes;
  summary["failed_realisations"] = failed;  // left out of every statistic above
  summary["units"] = "dimensionless: C = 1, L = 1; times in L^2/C";
  summary["wall_time_s"] = data.wall_time_s;
  write_json_atomically(dir / "summary.json", summary);
  render_figures("coarsen2d_ensemble", dir);
  return summary;
}

}  // namespace nvs::coarsen2d
