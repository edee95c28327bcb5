// The 2D model's part of the shared ensemble machinery, and its statistics (cone_ensemble.hpp).
#include "coarsen2d/cone_ensemble.hpp"

#include "common/atomic_file.hpp"
#include "common/figures.hpp"
#include "common/tau_statistics.hpp"

#include <algorithm>

namespace nvs::coarsen2d {

nlohmann::json ConeEnsemble::description(const EnsembleSpec& s) {
  return {{"heaps", s.heaps}, {"layout", to_string(s.layout)}, {"L", s.model.L}, {"bc", to_string(s.model.bc)},
          {"tan_alpha", s.model.tan_alpha}, {"C", s.model.C}, {"rtol", s.run.rtol}, {"heights", to_string(s.run.heights)},
          {"merge_distance", s.run.merge_distance}};
}

EnsembleSpec ConeEnsemble::spec(const nlohmann::json& j, const std::filesystem::path& file) {
  EnsembleSpec s;
  s.heaps = j.at("heaps").get<int>();
  s.layout = parse_layout(j.at("layout").get<std::string>(), file.string() + ": layout");
  s.model.L = j.at("L").get<double>();
  s.model.bc = parse_box_boundary(j.at("bc").get<std::string>(), file.string() + ": bc");
  s.model.tan_alpha = j.at("tan_alpha").get<double>();
  s.model.C = j.at("C").get<double>();
  s.run.rtol = j.at("rtol").get<double>();
  s.run.heights = parse_height_method(j.at("heights").get<std::string>(), file.string() + ": heights");
  s.run.merge_distance = j.at("merge_distance").get<double>();
  return s;
}

MergeTimesLayout<RealisationRecord> ConeEnsemble::merge_times_layout(const EnsembleSpec& spec) {
  return {spec.heaps,
          {{"final_heaps", &RealisationRecord::final_heaps, spec.heaps},
           {"squeeze_merges", &RealisationRecord::squeeze_merges, std::max(0, spec.heaps - 1)}},
          TimeColumns::ellipsis};
}

void ConeEnsemble::run_realisation(const EnsembleSpec& spec, RealisationRecord& record, EnsembleData&) {
  const auto cones = initial_cones(spec.heaps, spec.layout, spec.seed, record.index, spec.model);
  const RunResult result = simulate_cones(cones, spec.model, spec.run);
  for (const auto& e : result.events) record.merge_times.push_back(e.time);
  record.final_heaps = static_cast<int>(result.final_heaps.size());
  record.squeeze_merges = result.squeeze_merges;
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
