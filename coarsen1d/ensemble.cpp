#include "ensemble.hpp"

#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/ensemble_shards.hpp"
#include "common/error.hpp"
#include "common/number_format.hpp"
#include "common/progress.hpp"
#include "common/thread_pool.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>

namespace nvs::coarsen1d {

namespace {

void count_slopes(const Landscape& landscape, double length, std::array<std::uint64_t, slope_bins + 1>& counts) {
  const double n = static_cast<double>(landscape.size());
  for (const auto* side : {&landscape.l, &landscape.r}) {
    for (double slope : *side) {
      const double s = slope * n / length;
      const int bin = s < 0.0 ? 0 : static_cast<int>(std::floor(s / slope_bin_width));
      ++counts[static_cast<std::size_t>(std::min(bin, slope_bins))];
    }
  }
}

nlohmann::json spec_json(const EnsembleSpec& spec) {
  return {{"runs", spec.runs},
          {"heaps", spec.initial.heaps},
          {"seed", spec.seed},
          {"dist", to_string(spec.initial.distribution)},
          {"sigma", spec.initial.sigma},
          {"length", spec.initial.length},
          {"bc", to_string(spec.params.boundary)},
          {"C", spec.params.C},
          {"tan_alpha", spec.params.tan_alpha},
          {"model", to_string(spec.run.model)},
          {"integrator", to_string(spec.run.integrator)},
          {"rtol", spec.run.rtol},
          {"atol", spec.run.atol},
          {"bed_height", spec.run.bed_height_fraction},
          {"fit_range", {spec.fit_min, spec.fit_max}}};
}

EnsembleSpec spec_from_json(const nlohmann::json& j, const std::string& source) {
  try {
    EnsembleSpec spec;
    spec.runs = j.at("runs").get<int>();
    spec.initial.heaps = j.at("heaps").get<int>();
    if (spec.initial.heaps < 1) throw InputError(source + ": heaps = " + std::to_string(spec.initial.heaps) + ": need at least 1");
    spec.seed = j.at("seed").get<std::uint64_t>();
    spec.initial.distribution = parse_distribution(j.at("dist").get<std::string>(), source);
    spec.initial.sigma = j.at("sigma").get<double>();
    spec.initial.length = j.at("length").get<double>();
    spec.params.boundary = parse_boundary(j.at("bc").get<std::string>(), source);
    spec.params.C = j.at("C").get<double>();
    spec.params.tan_alpha = j.at("tan_alpha").get<double>();
    spec.run.model = parse_model(j.at("model").get<std::string>(), source);
    spec.run.integrator = parse_integrator(j.at("integrator").get<std::string>(), source);
    spec.run.rtol = j.at("rtol").get<double>();
    spec.run.atol = j.at("atol").get<double>();
    spec.run.bed_height_fraction = j.at("bed_height").get<double>();
    spec.fit_min = j.at("fit_range").at(0).get<int>();
    spec.fit_max = j.at("fit_range").at(1).get<int>();
    spec.shard_index = j.at("shard").at(0).get<int>();
    spec.shard_count = j.at("shard").at(1).get<int>();
    return spec;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": malformed ensemble description: " + e.what());
  }
}

}  // namespace

EnsembleData run_ensemble(const EnsembleSpec& spec, BatchJournal* journal) {
  const auto start = std::chrono::steady_clock::now();
  EnsembleData data;
  data.spec = spec;
  const std::vector<std::uint64_t> indices = shard_realisations(spec.runs, spec.shard_index, spec.shard_count);
  data.records.resize(indices.size());
  const std::size_t levels = static_cast<std::size_t>(spec.initial.heaps) + 1;
  data.slope_counts.assign(levels, {});
  auto add_counts = [&](const SlopeCounts& counts) {
    for (std::size_t n = 0; n < levels; ++n) {
      for (std::size_t b = 0; b <= slope_bins; ++b) data.slope_counts[n][b] += counts[n][b];
    }
  };
  // The slots still to run; a journal's finished batches are read back instead.
  std::vector<std::size_t> to_run;
  std::vector<SlopeCounts> batch_counts;
  std::vector<std::unique_ptr<std::mutex>> batch_locks;
  if (journal) {
    batch_counts.resize(journal->batches());  // each filled while its batch is under way, and freed when it is written
    for (std::size_t b = 0; b < journal->batches(); ++b) batch_locks.push_back(std::make_unique<std::mutex>());
    to_run = journal->slots_to_run(read_ensemble_raw, [](const EnsembleData& d) { return ensemble_description(d.spec); },
                                   [&](std::size_t b, EnsembleData& batch) {
                                     for (std::size_t slot = journal->first_slot(b); slot < journal->end_slot(b); ++slot) {
                                       data.records[slot] = std::move(batch.records[slot - journal->first_slot(b)]);
                                     }
                                     add_counts(batch.slope_counts);
                                   });
  } else {
    for (std::size_t slot = 0; slot < indices.size(); ++slot) to_run.push_back(slot);
  }
  std::mutex total_lock;
  Progress progress("coarsen1d ensemble", to_run.size());
  parallel_for(to_run.size(), resolve_thread_count(spec.threads), [&](std::size_t job, unsigned) {
    const std::size_t slot = to_run[job];
    const std::uint64_t k = indices[slot];
    const Landscape initial = realisation_landscape(spec.initial, spec.params.boundary, spec.seed, k);
    SlopeCounts own(levels);
    count_slopes(initial, spec.initial.length, own[initial.size()]);
    RealisationRecord record;
    record.index = k;
    const EventObserver on_event = [&](const MergeEvent& event, const Landscape& after) {
      if (event.kind != EventKind::merge) return;
      record.merge_times.push_back(event.time);
      count_slopes(after, spec.initial.length, own[after.size()]);
    };
    try {
      simulate(initial, spec.params, spec.run, {}, on_event);
    } catch (const SolverError& e) {
      record.failure = e.what();  // its slopes are left out with it
    }
    const bool counted = record.failure.empty();
    data.records[slot] = std::move(record);
    progress.advance();
    if (!journal) {
      if (!counted) return;
      const std::lock_guard<std::mutex> hold(total_lock);
      add_counts(own);
      return;
    }
    const std::size_t b = journal->batch_of(slot);
    if (counted) {
      const std::lock_guard<std::mutex> hold(*batch_locks[b]);
      if (batch_counts[b].empty()) batch_counts[b].assign(levels, {});
      for (std::size_t n = 0; n < levels; ++n) {
        for (std::size_t bin = 0; bin <= slope_bins; ++bin) batch_counts[b][n][bin] += own[n][bin];
      }
    }
    if (!journal->finish_slot(slot)) return;
    EnsembleData batch;
    batch.spec = spec;
    batch.records.assign(data.records.begin() + static_cast<std::ptrdiff_t>(journal->first_slot(b)),
                         data.records.begin() + static_cast<std::ptrdiff_t>(journal->end_slot(b)));
    batch.slope_counts.swap(batch_counts[b]);
    if (batch.slope_counts.empty()) batch.slope_counts.assign(levels, {});  // every realisation of the batch failed
    journal->write_batch(b, [&](const std::filesystem::path& folder) { write_ensemble_raw(batch, folder); });
    const std::lock_guard<std::mutex> hold(total_lock);
    add_counts(batch.slope_counts);
  });
  data.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return data;
}

nlohmann::json ensemble_description(const EnsembleSpec& spec) {
  nlohmann::json description = spec_json(spec);
  description["shard"] = {spec.shard_index, spec.shard_count};
  return description;
}

EnsembleSpec ensemble_spec(const nlohmann::json& description, const std::string& source) { return spec_from_json(description, source); }

void write_ensemble_raw(const EnsembleData& data, const std::filesystem::path& dir) {
  const int heaps = data.spec.initial.heaps;
  std::ostringstream merges;
  merges << "realisation,merges";
  for (int k = 1; k < heaps; ++k) merges << ",t_" << k;
  merges << '\n';
  for (const auto& record : data.records) {
    merges << record.index << ',' << record.merge_times.size();
    for (double t : record.merge_times) merges << ',' << format_double(t);
    merges << '\n';
  }
  write_file_atomically(dir / "merge_times.csv", merges.str());
  CsvText counts({"N", "bin", "count"});
  for (std::size_t n = 1; n < data.slope_counts.size(); ++n) {
    for (std::size_t b = 0; b <= slope_bins; ++b) {
      counts << static_cast<long long>(n) << static_cast<long long>(b) << static_cast<long long>(data.slope_counts[n][b]);
      counts.end_row();
    }
  }
  write_file_atomically(dir / "slope_counts.csv", counts.text());
  nlohmann::json description = ensemble_description(data.spec);
  description["wall_time_s"] = data.wall_time_s;
  nlohmann::json failures = nlohmann::json::object();
  for (const auto& record : data.records) {
    if (!record.failure.empty()) failures[std::to_string(record.index)] = record.failure;
  }
  description["failures"] = failures;
  write_json_atomically(dir / "ensemble.json", description);
}

EnsembleData read_ensemble_raw(const std::filesystem::path& dir) {
  const auto description_path = dir / "ensemble.json";
  std::ifstream description_file(description_path);
  if (!description_file) throw InputError(description_path.string() + ": cannot open (is " + dir.string() + " an ensemble folder?)");
  nlohmann::json description;
  try {
    description = nlohmann::json::parse(description_file);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(description_path.string() + ": not valid JSON: " + e.what());
  }
  EnsembleData data;
  data.spec = spec_from_json(description, description_path.string());
  data.wall_time_s = description.value("wall_time_s", 0.0);
  const nlohmann::json failures = description.value("failures", nlohmann::json::object());

  const auto merges_path = dir / "merge_times.csv";
  std::ifstream merges(merges_path);
  if (!merges) throw InputError(merges_path.string() + ": cannot open");
  std::string line;
  std::getline(merges, line);
  int line_number = 1;
  while (std::getline(merges, line)) {
    ++line_number;
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    auto fail = [&](const std::string& what) {
      throw InputError(merges_path.string() + ":" + std::to_string(line_number) + ": " + what);
    };
    if (fields.size() < 2) fail("expected realisation,merges,...");
    RealisationRecord record;
    std::size_t merges_count = 0;
    if (std::from_chars(fields[0].data(), fields[0].data() + fields[0].size(), record.index).ec != std::errc() ||
        std::from_chars(fields[1].data(), fields[1].data() + fields[1].size(), merges_count).ec != std::errc() ||
        fields.size() != merges_count + 2) {
      fail("malformed record '" + line.substr(0, 60) + "'");
    }
    // N0 heaps merge at most N0 - 1 times; more would index lifetimes of N < 1 heaps.
    if (merges_count > static_cast<std::size_t>(data.spec.initial.heaps - 1)) {
      fail(std::to_string(merges_count) + " merges, but " + std::to_string(data.spec.initial.heaps) +
           " heaps merge at most " + std::to_string(data.spec.initial.heaps - 1) + " times");
    }
    for (std::size_t k = 0; k < merges_count; ++k) {
      double t = 0.0;
      const auto& f = fields[k + 2];
      if (std::from_chars(f.data(), f.data() + f.size(), t).ec != std::errc() || !std::isfinite(t)) {
        fail("merge time '" + f + "' is not a finite number");
      }
      record.merge_times.push_back(t);
    }
    const auto failure = failures.find(std::to_string(record.index));
    if (failure != failures.end() && failure->is_string()) record.failure = failure->get<std::string>();
    data.records.push_back(std::move(record));
  }
  const CsvTable counts = read_numeric_csv(dir / "slope_counts.csv", {"N", "bin", "count"});
  data.slope_counts.assign(static_cast<std::size_t>(data.spec.initial.heaps) + 1, {});
  // Each value is checked as a double before it becomes an index or a count: the cast of a
  // negative, fractional or huge value is undefined.
  auto whole_below = [](double value, double limit) { return value >= 0.0 && value < limit && value == std::floor(value); };
  constexpr double count_limit = 0x1p63;
  for (std::size_t i = 0; i < counts.rows.size(); ++i) {
    const auto& row = counts.rows[i];
    const std::string where = (dir / "slope_counts.csv").string() + ":" + std::to_string(counts.line_numbers[i]) + ": ";
    if (!whole_below(row[0], static_cast<double>(data.slope_counts.size())) ||
        !whole_below(row[1], static_cast<double>(slope_bins + 1))) {
      throw InputError(where + "N = " + format_double(row[0]) + ", bin = " + format_double(row[1]) +
                       " out of range (N a whole number up to " + std::to_string(data.spec.initial.heaps) +
                       ", bin up to " + std::to_string(slope_bins) + ")");
    }
    if (!whole_below(row[2], count_limit)) {
      throw InputError(where + "count " + format_double(row[2]) + " is not a whole number in [0, 2^63)");
    }
    data.slope_counts[static_cast<std::size_t>(row[0])][static_cast<std::size_t>(row[1])] =
        static_cast<std::uint64_t>(row[2]);
  }
  return data;
}

EnsembleData combine_shards(const std::vector<std::filesystem::path>& dirs) {
  EnsembleData combined;
  ShardCheck check;
  for (const auto& dir : dirs) {
    EnsembleData shard = read_ensemble_raw(dir);
    check.add(dir, ensemble_description(shard.spec));
    if (combined.records.empty() && combined.slope_counts.empty()) {
      combined.spec = shard.spec;
      combined.slope_counts.assign(shard.slope_counts.size(), {});
    }
    for (auto& record : shard.records) combined.records.push_back(std::move(record));
    for (std::size_t n = 0; n < shard.slope_counts.size(); ++n) {
      for (std::size_t b = 0; b <= slope_bins; ++b) combined.slope_counts[n][b] += shard.slope_counts[n][b];
    }
    combined.wall_time_s += shard.wall_time_s;
  }
  check.require_complete();
  std::sort(combined.records.begin(), combined.records.end(),
            [](const RealisationRecord& a, const RealisationRecord& b) { return a.index < b.index; });
  combined.spec.shard_index = 0;
  combined.spec.shard_count = 1;
  return combined;
}

}  // namespace nvs::coarsen1d
