// Options shared by the coarsen1d verbs (model, boundary, integrator, initial distribution) and
// their conversion into the library's parameter structs, with each value checked.
#pragma once

#include "cli/cli_support.hpp"
#include "coarsen1d/initial_states.hpp"
#include "coarsen1d/simulate.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>

namespace nvs::cli {

using namespace nvs::coarsen1d;

struct ModelOptions {
  std::string bc = "periodic";
  double C = 1.0;
  std::string model = "slopes";
  std::string integrator;
  double rtol = 0.0;
  double atol = 0.0;
  std::string dist = "uniform";
  double sigma = 0.2;
  double bed_height = RunOptions{}.bed_height_fraction;
};

inline void add_model_options(CLI::App* verb, ModelOptions& o, bool with_atol) {
  verb->add_option("--bc", o.bc, "boundary: periodic (ring) or walls (reflecting)")->capture_default_str();
  verb->add_option("--model", o.model, "slopes (eq. 4.4-4.5) or area (section 4.7)")->capture_default_str();
  verb->add_option("--integrator", o.integrator, "cvode-bdf, cvode-adams, arkode-erk, gsl-rk8pd or nvs-dopri5");
  verb->add_option("--rtol", o.rtol, "relative tolerance of the integrator");
  if (with_atol) verb->add_option("--atol", o.atol, "absolute tolerance (default rtol * 1e-3 * shortest initial slope, at least machine epsilon * mean slope)");
  verb->add_option("--dist", o.dist, "initial slope distribution: uniform or normal")->capture_default_str();
  verb->add_option("--sigma", o.sigma, "normal distribution: relative width")->capture_default_str();
  verb->add_option("--bed-height", o.bed_height,
                   "area model: mean initial surface height above the floor, as a fraction of L")
      ->capture_default_str();
}

inline ModelParams model_params(const ModelOptions& o, bool with_C) {
  ModelParams params;
  params.boundary = parse_boundary(o.bc, "--bc");
  if (with_C) {
    require_non_negative(o.C, "--C");
    params.C = o.C;
  }
  return params;
}

inline void check_distribution(const ModelOptions& o) {
  parse_distribution(o.dist, "--dist");
  if (!std::isfinite(o.sigma) || o.sigma <= 0.0) throw InputError("--sigma = " + format_double(o.sigma) + ": must be positive");
}

inline RunOptions run_options(const ModelOptions& o, double default_rtol, IntegratorKind default_integrator) {
  RunOptions options;
  options.model = parse_model(o.model, "--model");
  options.integrator = o.integrator.empty() ? default_integrator : parse_integrator(o.integrator, "--integrator");
  options.rtol = o.rtol == 0.0 ? default_rtol : o.rtol;
  require_positive(options.rtol, "--rtol");
  if (o.atol != 0.0) require_positive(o.atol, "--atol");
  options.atol = o.atol;
  require_positive(o.bed_height, "--bed-height");
  options.bed_height_fraction = o.bed_height;
  return options;
}

inline nlohmann::json stats_json(const SolverStats& s) {
  return {{"steps", s.steps}, {"rhs_evals", s.rhs_evals}, {"jacobian_evals", s.jacobian_evals},
          {"newton_iterations", s.newton_iterations}, {"root_evals", s.root_evals}, {"segments", s.segments}};
}

}  // namespace nvs::cli
