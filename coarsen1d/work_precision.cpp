#include "work_precision.hpp"

#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/error.hpp"
#include "common/figures.hpp"
#include "common/number_format.hpp"
#include "common/statistics.hpp"
#include "coarsen1d/initial_states.hpp"
#include "coarsen1d/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace nvs::coarsen1d {

namespace {

// The two references must agree to this relative precision for the study to mean anything.
constexpr double reference_agreement_required = 1e-9;
constexpr double criterion_fraction_of_statistical_error = 0.1;

struct SetRun {
  std::vector<std::vector<MergeEvent>> events;
  double wall_time_s = 0.0;
  long rhs_evals = 0;
  long steps = 0;
};

SetRun run_set(const std::vector<Landscape>& set, const ModelParams& params, IntegratorKind integrator, double rtol) {
  SetRun out;
  RunOptions options;
  options.integrator = integrator;
  options.rtol = rtol;
  const auto start = std::chrono::steady_clock::now();
  for (const auto& initial : set) {
    const RunResult result = simulate(initial, params, options);
    out.events.push_back(result.events);
    out.rhs_evals += result.stats.rhs_evals;
    out.steps += result.stats.steps;
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

bool same_event(const MergeEvent& a, const MergeEvent& b) {
  return a.n_before == b.n_before && a.heap == b.heap && a.side == b.side && a.kind == b.kind;
}

struct Comparison {
  double max_rel = 0.0;
  double mean_rel = 0.0;
  int mismatches = 0;
};

// Merge times compared event by event up to the first event whose identity differs.
Comparison compare(const SetRun& run, const SetRun& reference) {
  Comparison c;
  double sum = 0.0;
  long count = 0;
  for (std::size_t r = 0; r < reference.events.size(); ++r) {
    const auto& a = run.events[r];
    const auto& b = reference.events[r];
    const std::size_t common = std::min(a.size(), b.size());
    bool matched = a.size() == b.size();
    for (std::size_t k = 0; k < common; ++k) {
      if (!same_event(a[k], b[k])) {
        matched = false;
        break;
      }
      const double rel = std::abs(a[k].time - b[k].time) / std::abs(b[k].time);
      c.max_rel = std::max(c.max_rel, rel);
      sum += rel;
      ++count;
    }
    if (!matched) ++c.mismatches;
  }
  c.mean_rel = count > 0 ? sum / static_cast<double>(count) : 0.0;
  return c;
}

// Mean lifetime of each N-heap state over the set (index N).
std::vector<std::vector<double>> lifetimes(const SetRun& run, int heaps) {
  std::vector<std::vector<double>> out(static_cast<std::size_t>(heaps) + 1);
  for (const auto& events : run.events) {
    double previous = 0.0;
    for (const auto& e : events) {
      if (e.kind != EventKind::merge) continue;
      out[static_cast<std::size_t>(e.n_before)].push_back(e.time - previous);
      previous = e.time;
    }
  }
  return out;
}

}  // namespace

WorkPrecisionResult run_work_precision(const WorkPrecisionSpec& spec) {
  ModelParams params;
  params.boundary = spec.boundary;
  InitialStateSpec initial{spec.heaps, InitialDistribution::uniform, 0.2, 1.0};
  std::vector<Landscape> set;
  for (int k = 0; k < spec.realisations; ++k) {
    set.push_back(realisation_landscape(initial, spec.boundary, spec.seed, static_cast<std::uint64_t>(k)));
  }
  const SetRun reference = run_set(set, params, spec.reference_a, spec.reference_rtol);
  const SetRun second = run_set(set, params, spec.reference_b, spec.reference_rtol);
  const Comparison agreement = compare(second, reference);
  WorkPrecisionResult result;
  result.reference_disagreement = agreement.max_rel;
  if (agreement.mismatches > 0 || agreement.max_rel > reference_agreement_required) {
    throw SolverError("work-precision: the references " + to_string(spec.reference_a) + " and " +
                      to_string(spec.reference_b) + " at rtol " + format_double(spec.reference_rtol) +
                      " disagree (largest relative difference " + format_double(agreement.max_rel) + ", " +
                      std::to_string(agreement.mismatches) + " differing event sequences)");
  }
  const auto reference_lifetimes = lifetimes(reference, spec.heaps);
  std::vector<double> reference_tau(reference_lifetimes.size(), 0.0);
  result.statistical_rel_error = INFINITY;
  for (int n = spec.fit_min; n <= std::min(spec.fit_max, spec.heaps); ++n) {
    const SampleSummary s = summarize(reference_lifetimes[static_cast<std::size_t>(n)]);
    reference_tau[static_cast<std::size_t>(n)] = s.mean;
    if (s.count < 2 || !(s.mean > 0.0)) continue;
    const double sd = s.stderr_of_mean * std::sqrt(static_cast<double>(s.count));
    result.statistical_rel_error =
        std::min(result.statistical_rel_error, sd / s.mean / std::sqrt(static_cast<double>(spec.ensemble_runs_for_criterion)));
  }
  const double threshold = criterion_fraction_of_statistical_error * result.statistical_rel_error;
  result.recommendation = nlohmann::json::object();
  for (IntegratorKind integrator : all_integrators()) {
    for (double rtol : spec.rtols) {
      const SetRun run = run_set(set, params, integrator, rtol);
      const Comparison c = compare(run, reference);
      WorkPrecisionRow row;
      row.integrator = integrator;
      row.rtol = rtol;
      row.max_rel_error = c.max_rel;
      row.mean_rel_error = c.mean_rel;
      row.sequence_mismatches = c.mismatches;
      row.wall_time_s = run.wall_time_s;
      row.rhs_evals = run.rhs_evals;
      row.steps = run.steps;
      const auto run_lifetimes = lifetimes(run, spec.heaps);
      for (int n = spec.fit_min; n <= std::min(spec.fit_max, spec.heaps); ++n) {
        const double ref = reference_tau[static_cast<std::size_t>(n)];
        if (!(ref > 0.0)) continue;
        const SampleSummary s = summarize(run_lifetimes[static_cast<std::size_t>(n)]);
        row.max_rel_error_tau = std::max(row.max_rel_error_tau, std::abs(s.mean - ref) / ref);
      }
      result.rows.push_back(row);
    }
    const auto acceptable = std::find_if(result.rows.begin(), result.rows.end(), [&](const WorkPrecisionRow& r) {
      return r.integrator == integrator && r.max_rel_error_tau <= threshold;
    });
    nlohmann::json entry = {{"loosest_rtol", nullptr}};
    if (acceptable != result.rows.end()) {
      entry["loosest_rtol"] = acceptable->rtol;
      entry["wall_time_s"] = acceptable->wall_time_s;
      entry["max_rel_error_tau"] = acceptable->max_rel_error_tau;
    }
    result.recommendation[to_string(integrator)] = entry;
  }
  result.recommendation["threshold_rel_error_tau"] = threshold;
  return result;
}

nlohmann::json write_work_precision(const WorkPrecisionResult& result, const WorkPrecisionSpec& spec, const std::filesystem::path& dir) {
  CsvText csv({"integrator", "rtol", "max_rel_error", "wall_time_s", "rhs_evals", "steps", "mean_rel_error",
               "max_rel_error_tau", "sequence_mismatches"});
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : result.rows) {
    csv << to_string(row.integrator) << row.rtol << row.max_rel_error << row.wall_time_s
        << static_cast<long long>(row.rhs_evals) << static_cast<long long>(row.steps) << row.mean_rel_error
        << row.max_rel_error_tau << static_cast<long long>(row.sequence_mismatches);
    csv.end_row();
    rows.push_back({{"integrator", to_string(row.integrator)}, {"rtol", row.rtol}, {"max_rel_error", row.max_rel_error},
                    {"mean_rel_error", row.mean_rel_error}, {"max_rel_error_tau", row.max_rel_error_tau},
                    {"wall_time_s", row.wall_time_s}, {"rhs_evals", row.rhs_evals}, {"steps", row.steps},
                    {"sequence_mismatches", row.sequence_mismatches}});
  }
  write_file_atomically(dir / "work_precision.csv", csv.text());
  nlohmann::json out = {{"rows", rows},
                        {"realisations", spec.realisations},
                        {"heaps", spec.heaps},
                        {"seed", spec.seed},
                        {"bc", to_string(spec.boundary)},
                        {"reference", {{"integrators", {to_string(spec.reference_a), to_string(spec.reference_b)}},
                                       {"rtol", spec.reference_rtol},
                                       {"max_rel_disagreement", result.reference_disagreement}}},
                        {"statistical_rel_error_tau_at_runs", {{"runs", spec.ensemble_runs_for_criterion},
                                                               {"value", result.statistical_rel_error}}},
                        {"recommendation", result.recommendation}};
  write_json_atomically(dir / "work_precision.json", out);
  render_figures("coarsen1d_work_precision", dir);
  return out;
}

}  // namespace nvs::coarsen1d
