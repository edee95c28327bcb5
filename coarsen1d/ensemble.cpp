// The 1D model's part of the shared ensemble machinery (ensemble.hpp, common/ensemble_model.hpp).
#include "ensemble.hpp"

#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/error.hpp"
#include "common/number_format.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace

nlohmann::json LandscapeEnsemble::description(const EnsembleSpec& spec) {
  return {{"heaps", spec.initial.heaps},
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
          {"bed_height", spec.run.bed_height_fraction}};
}

EnsembleSpec LandscapeEnsemble::spec(const nlohmann::json& j, const std::filesystem::path& source) {
  EnsembleSpec spec;
  spec.initial.heaps = j.at("heaps").get<int>();
  if (spec.initial.heaps < 1) throw InputError(source.string() + ": heaps = " + std::to_string(spec.initial.heaps) + ": need at least 1");
  spec.initial.distribution = parse_distribution(j.at("dist").get<std::string>(), source.string());
  spec.initial.sigma = j.at("sigma").get<double>();
  spec.initial.length = j.at("length").get<double>();
  spec.params.boundary = parse_boundary(j.at("bc").get<std::string>(), source.string());
  spec.params.C = j.at("C").get<double>();
  spec.params.tan_alpha = j.at("tan_alpha").get<double>();
  spec.run.model = parse_model(j.at("model").get<std::string>(), source.string());
  spec.run.integrator = parse_integrator(j.at("integrator").get<std::string>(), source.string());
  spec.run.rtol = j.at("rtol").get<double>();
  spec.run.atol = j.at("atol").get<double>();
  spec.run.bed_height_fraction = j.at("bed_height").get<double>();
  return spec;
}

MergeTimesLayout<RealisationRecord> LandscapeEnsemble::merge_times_layout(const EnsembleSpec& spec) {
  return {spec.initial.heaps, {}, TimeColumns::numbered};
}

void LandscapeEnsemble::run_realisation(const EnsembleSpec& spec, RealisationRecord& record, EnsembleData& tallies) {
  const Landscape initial = realisation_landscape(spec.initial, spec.params.boundary, spec.seed, record.index);
  count_slopes(initial, spec.initial.length, tallies.slope_counts[initial.size()]);
  const EventObserver on_event = [&](const MergeEvent& event, const Landscape& after) {
    if (event.kind != EventKind::merge) return;
    record.merge_times.push_back(event.time);
    count_slopes(after, spec.initial.length, tallies.slope_counts[after.size()]);
  };
  simulate(initial, spec.params, spec.run, {}, on_event);
}

void LandscapeEnsemble::zero_tallies(EnsembleData& data) {
  data.slope_counts.assign(static_cast<std::size_t>(data.spec.initial.heaps) + 1, {});
}

void LandscapeEnsemble::add_tallies(EnsembleData& into, const EnsembleData& from) {
  for (std::size_t n = 0; n < from.slope_counts.size(); ++n) {
    for (std::size_t b = 0; b <= slope_bins; ++b) into.slope_counts[n][b] += from.slope_counts[n][b];
  }
}

void LandscapeEnsemble::write_tallies(const EnsembleData& data, const std::filesystem::path& dir) {
  CsvText counts({"N", "bin", "count"});
  for (std::size_t n = 1; n < data.slope_counts.size(); ++n) {
    for (std::size_t b = 0; b <= slope_bins; ++b) {
      counts << static_cast<long long>(n) << static_cast<long long>(b) << static_cast<long long>(data.slope_counts[n][b]);
      counts.end_row();
    }
  }
  write_file_atomically(dir / "slope_counts.csv", counts.text());
}

void LandscapeEnsemble::read_tallies(EnsembleData& data, const std::filesystem::path& dir) {
  const CsvTable counts = read_numeric_csv(dir / "slope_counts.csv", {"N", "bin", "count"});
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
}

}  // namespace nvs::coarsen1d
