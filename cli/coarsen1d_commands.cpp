// `nvs coarsen1d ...`: the 1D coarsening model (thesis sections 4.4-4.7). Verbs: run (one
// realisation), ensemble (tau_N statistics over many), combine (merge ensemble shards), fit-c (C
// from peak trajectories), work-precision (integrator error against cost), figures (render again).
#include "cli/cli_support.hpp"
#include "cli/coarsen1d_options.hpp"
#include "cli/commands.hpp"
#include "coarsen1d/initial_states.hpp"
#include "coarsen1d/simulate.hpp"
#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/figures.hpp"

#include <charconv>
#include <cmath>
#include <memory>
#include <sstream>

namespace nvs::cli {

namespace {

using namespace nvs::coarsen1d;

Landscape read_init_file(const std::string& path, Boundary boundary) {
  const CsvTable table = read_numeric_csv(path, {"l", "r"});
  Landscape landscape;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    for (int c = 0; c < 2; ++c) {
      const double value = table.rows[i][static_cast<std::size_t>(c)];
      if (!(value > 0.0)) {
        throw InputError(path + ":" + std::to_string(table.line_numbers[i]) + ": " + (c == 0 ? "l" : "r") + " = " +
                         format_double(value) + " (slope lengths must be positive)");
      }
    }
    landscape.l.push_back(table.rows[i][0]);
    landscape.r.push_back(table.rows[i][1]);
  }
  if (landscape.l.empty()) throw InputError(path + ": no heaps (need at least one row after the header l,r)");
  validate_landscape(landscape, boundary, path);
  return landscape;
}

nlohmann::json events_json(const std::vector<MergeEvent>& events) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : events) {
    list.push_back({{"time", e.time}, {"n_before", e.n_before}, {"heap", e.heap}, {"side", to_string(e.side)},
                    {"kind", to_string(e.kind)}});
  }
  return list;
}

void add_run(CLI::App& group) {
  struct Options {
    ModelOptions model;
    std::string init;
    int heaps = 0;
    long long seed = -1;
    double t_end = INFINITY;
    std::string events_out, trajectory_out;
    double every = 0.0;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("run", "integrate one realisation and report its merge events");
  auto* init = verb->add_option("--init", o->init, "CSV with header l,r, one row per heap from left to right");
  auto* heaps = verb->add_option("--heaps", o->heaps, "number of heaps N0 of a drawn initial state");
  auto* seed = verb->add_option("--seed", o->seed, "seed of the drawn initial state (realisation 0 of that seed)");
  init->excludes(heaps);
  heaps->needs(seed);
  verb->add_option("--C", o->model.C, "mobility constant C of eq. 4.1")->capture_default_str();
  add_model_options(verb, o->model, true);
  verb->add_option("--t-end", o->t_end, "stop at this time (default: until nothing can merge)");
  verb->add_option("--events", o->events_out, "write events CSV time,n_before,heap,side,kind");
  auto* trajectory = verb->add_option("--trajectory", o->trajectory_out, "write peaks CSV t,heap,x,z,l,r");
  auto* every = verb->add_option("--every", o->every, "trajectory output interval");
  trajectory->needs(every);
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    ModelParams params = model_params(o->model, true);
    RunOptions options = run_options(o->model, 1e-8, IntegratorKind::dopri5);
    if (!(o->t_end > 0.0)) throw InputError("--t-end = " + format_double(o->t_end) + ": must be positive");
    options.t_end = o->t_end;
    Landscape initial;
    if (!o->init.empty()) {
      initial = read_init_file(o->init, params.boundary);
    } else if (o->heaps != 0 || o->seed >= 0) {
      if (o->heaps < 1) throw InputError("--heaps = " + std::to_string(o->heaps) + ": need at least 1 heap");
      if (o->seed < 0) throw InputError("--seed = " + std::to_string(o->seed) + ": must be a non-negative integer");
      check_distribution(o->model);
      InitialStateSpec spec{o->heaps, parse_distribution(o->model.dist, "--dist"), o->model.sigma, 1.0};
      initial = realisation_landscape(spec, params.boundary, static_cast<std::uint64_t>(o->seed), 0);
    } else {
      throw InputError("run needs --init FILE or --heaps N --seed S");
    }
    TrajectoryRequest request;
    CsvText trajectory_csv({"t", "heap", "x", "z", "l", "r"});
    if (!o->trajectory_out.empty()) {
      require_positive(o->every, "--every");
      request.every = o->every;
      request.observer = [&trajectory_csv](const Snapshot& s) {
        for (std::size_t i = 0; i < s.ids.size(); ++i) {
          trajectory_csv << s.t << static_cast<long long>(s.ids[i]) << s.x[i] << s.z[i] << s.l[i] << s.r[i];
          trajectory_csv.end_row();
        }
      };
    }
    const RunResult result = simulate(initial, params, options, request);
    if (!o->events_out.empty()) {
      CsvText csv({"time", "n_before", "heap", "side", "kind"});
      for (const auto& e : result.events) {
        csv << e.time << static_cast<long long>(e.n_before) << static_cast<long long>(e.heap) << to_string(e.side)
            << to_string(e.kind);
        csv.end_row();
      }
      write_file_atomically(o->events_out, csv.text());
    }
    if (!o->trajectory_out.empty()) write_file_atomically(o->trajectory_out, trajectory_csv.text());
    nlohmann::json out = {{"events", events_json(result.events)},
                          {"final", {{"l", result.final_state.l}, {"r", result.final_state.r}}},
                          {"t_final", result.t_final},
                          {"wall_time_s", result.wall_time_s},
                          {"steps", result.stats.steps},
                          {"rhs_evals", result.stats.rhs_evals},
                          {"solver", stats_json(result.stats)},
                          {"inputs",
                           {{"heaps", initial.size()}, {"bc", to_string(params.boundary)}, {"C", params.C},
                            {"model", to_string(options.model)}, {"integrator", to_string(options.integrator)},
                            {"rtol", options.rtol}, {"t_end", std::isfinite(options.t_end) ? nlohmann::json(options.t_end) : nlohmann::json(nullptr)}}}};
    std::ostringstream text;
    text << "coarsen1d run: " << initial.size() << " heaps -> " << result.final_state.size() << " after "
         << result.events.size() << " events, t_final = " << format_double(result.t_final) << ", "
         << result.stats.steps << " steps, " << result.stats.rhs_evals << " rhs evaluations, "
         << result.wall_time_s << " s\n";
    report(o->json, out, text.str());
  });
}

void add_figures(CLI::App& group) {
  struct Options {
    std::string dir;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("figures", "render the figures of an ensemble or work-precision folder again");
  verb->add_option("dir", o->dir, "folder written by ensemble, combine or work-precision")->required();
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    const std::filesystem::path dir(o->dir);
    if (!std::filesystem::is_directory(dir)) throw InputError("figures: " + o->dir + " is not a folder");
    nlohmann::json rendered = nlohmann::json::array();
    const std::pair<const char*, const char*> families[] = {{"tau_N.csv", "coarsen1d_ensemble"},
                                                             {"work_precision.csv", "coarsen1d_work_precision"}};
    for (const auto& [table, script] : families) {
      if (std::filesystem::exists(dir / table) && render_figures(script, dir)) rendered.push_back(script);
    }
    if (rendered.empty()) throw InputError("figures: " + o->dir + " has no tau_N.csv or work_precision.csv to plot");
    report(o->json, {{"dir", o->dir}, {"rendered", rendered}}, "coarsen1d figures: rendered " + rendered.dump() + "\n");
  });
}

}  // namespace

void add_coarsen1d_commands(CLI::App& app) {
  auto* group = app.add_subcommand("coarsen1d", "1D Faraday-heap coarsening model (thesis sections 4.4-4.7)");
  group->require_subcommand(1);
  add_run(*group);
  add_ensemble_commands(*group);
  add_work_precision_command(*group);
  add_coarsen1d_fit_c_command(*group);
  add_figures(*group);
}

}  // namespace nvs::cli
