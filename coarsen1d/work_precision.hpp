// Error against cost for the 1D model's integrators (the module's "error against run time"
// report). A fixed set of realisations is integrated by every integrator at every tolerance; merge
// times are compared with a reference computed at rtol 1e-13 by two different integrators that
// must agree. Reported per (integrator, rtol): the largest and mean relative error of the merge
// times, the largest relative error of tau_N over the fit range, wall time, right-hand-side
// evaluations and steps; and per integrator the loosest tolerance whose tau_N error stays below a
// tenth of the statistical error of a 10,000-run ensemble.
#pragma once

#include "coarsen1d/integrator.hpp"
#include "coarsen1d/landscape.hpp"

#include <cstdint>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

namespace nvs::coarsen1d {

struct WorkPrecisionSpec {
  int realisations = 20;
  int heaps = 100;
  std::uint64_t seed = 20061;
  Boundary boundary = Boundary::periodic;
  std::vector<double> rtols = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  double reference_rtol = 1e-13;
  IntegratorKind reference_a = IntegratorKind::gsl_rk8pd;
  IntegratorKind reference_b = IntegratorKind::cvode_adams;
  int fit_min = 3;
  int fit_max = 50;
  int ensemble_runs_for_criterion = 10000;
};

struct WorkPrecisionRow {
  IntegratorKind integrator;
  double rtol = 0.0;
  double max_rel_error = 0.0;
  double mean_rel_error = 0.0;
  double max_rel_error_tau = 0.0;
  double wall_time_s = 0.0;
  long rhs_evals = 0;
  long steps = 0;
  int sequence_mismatches = 0;
};

struct WorkPrecisionResult {
  std::vector<WorkPrecisionRow> rows;
  double reference_disagreement = 0.0;  // largest relative difference of the two references
  double statistical_rel_error = 0.0;   // smallest relative stderr of tau_N at the criterion's run count
  nlohmann::json recommendation;        // per integrator: loosest acceptable rtol
};

WorkPrecisionResult run_work_precision(const WorkPrecisionSpec& spec);

// work_precision.csv, work_precision.json and the figure; returns what went into the JSON file.
nlohmann::json write_work_precision(const WorkPrecisionResult& result, const WorkPrecisionSpec& spec,
                          const std::filesystem::path& dir);

}  // namespace nvs::coarsen1d
