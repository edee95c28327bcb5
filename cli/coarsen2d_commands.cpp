// `nvs coarsen2d ...`: the 2D cone model of thesis section 4.8 (docs/design.md section 5). Verbs:
// cells (the additively weighted Voronoi cells of a set of cones and the integrals that drive eq.
// 4.8-4.9), run (one realisation and its merge events), ensemble (tau_N statistics over many),
// combine (merge shards).
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "coarsen2d/cell_integrals.hpp"
#include "coarsen2d/cone_dynamics.hpp"
#include "coarsen2d/cone_ensemble.hpp"
#include "coarsen2d/initial_cones.hpp"
#include "coarsen2d/snapshots.hpp"
#include "common/atomic_file.hpp"
#include "common/combine_shards.hpp"
#include "common/csv_table.hpp"
#include "common/ensemble_runner.hpp"
#include "common/figures.hpp"
#include "common/number_format.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <tuple>
#include <sstream>

namespace nvs::cli {

namespace {

using namespace nvs::coarsen2d;

struct ModelOptions {
  double L = 1.0, tan_alpha = default_tan_alpha, C = 1.0;
  std::string bc = "walls";
};

void add_model_options(CLI::App* verb, ModelOptions& o) {
  verb->add_option("--box", o.L, "side L of the box [0, L]^2")->capture_default_str();
  verb->add_option("--bc", o.bc, "walls (cells cut by the box) or periodic")->capture_default_str();
  verb->add_option("--tan-alpha", o.tan_alpha, "slope tan(alpha) of every cone (default tan 18.5 deg)");
  verb->add_option("--C", o.C, "mobility constant C of eq. 4.8-4.9")->capture_default_str();
}

ConeModel model_from(const ModelOptions& o) {
  ConeModel model{o.L, o.tan_alpha, o.C, parse_box_boundary(o.bc, "--bc")};
  validate_model(model, "");
  return model;
}

std::vector<Cone> read_cones(const std::string& path, const ConeModel& model) {
  const CsvTable table = read_numeric_csv(path, {"x", "y", "h"});
  std::vector<Cone> cones;
  for (const auto& row : table.rows) cones.push_back({row[0], row[1], row[2]});
  if (cones.empty()) throw InputError(path + ": no heaps (need at least one row after the header x,y,h)");
  validate_cones(cones, model, path, table.line_numbers);
  return cones;
}

void add_cells(CLI::App& group) {
  struct Options {
    ModelOptions model;
    std::string init;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("cells", "cells of the cone envelope and their integrals (area, volume, material, Ic, Is, I3)");
  verb->add_option("--init", o->init, "CSV with header x,y,h (apex and height), one row per heap")->required();
  add_model_options(verb, o->model);
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    const ConeModel model = model_from(o->model);
    const std::vector<Cone> cones = read_cones(o->init, model);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<CellIntegrals> cells = cone_cells(cones, model);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json heaps = nlohmann::json::array();
    std::ostringstream text;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const CellIntegrals& c = cells[i];
      const auto [vx, vy] = peak_velocity(c, model.C);
      heaps.push_back({{"id", i}, {"hidden", c.hidden}, {"area", c.area}, {"volume", c.volume}, {"material", c.material},
                       {"Ic", c.Ic}, {"Is", c.Is}, {"I3", c.I3}, {"vx", vx}, {"vy", vy}, {"neighbours", c.neighbours}});
      text << "heap " << i << (c.hidden ? " hidden" : "") << ": area " << c.area << ", material " << c.material
           << ", velocity (" << vx << ", " << vy << ")\n";
    }
    report(o->json, {{"heaps", heaps}, {"wall_time_s", wall}, {"box", model.L}, {"bc", to_string(model.bc)},
                     {"tan_alpha", model.tan_alpha}, {"C", model.C}},
           text.str());
  });
}

void add_run(CLI::App& group) {
  struct Options {
    ModelOptions model;
    RunOptions run;
    std::string init, layout = "grid", events_out, trajectory_out, snapshots_out, heights = "index-reduced";
    int heaps = 0;
    long long seed = -1, realisation = 0;
    double every = 0.0;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("run", "integrate one realisation and report its merge events");
  auto* init = verb->add_option("--init", o->init, "CSV with header x,y,h, one row per heap (the row is its id)");
  auto* heaps = verb->add_option("--heaps", o->heaps, "number of heaps N0 of a drawn initial state");
  auto* seed = verb->add_option("--seed", o->seed, "seed of the drawn initial state");
  verb->add_option("--realisation", o->realisation, "which realisation of that seed (as numbered by ensemble)")->capture_default_str();
  verb->add_option("--layout", o->layout, "grid (the thesis's perturbed grid; N0 a square) or random")->capture_default_str();
  init->excludes(heaps);
  heaps->needs(seed);
  add_model_options(verb, o->model);
  verb->add_option("--rtol", o->run.rtol, "integrator relative tolerance")->capture_default_str();
  verb->add_option("--heights", o->heights, "index-reduced (heights in the ODE) or newton (solved per right-hand side)")
      ->capture_default_str();
  verb->add_flag("--audit", o->run.audit_steps, "evaluate the material constraint at every step (max_material_drift over all steps)");
  verb->add_option("--t-end", o->run.t_end, "stop at this time (default: until the landscape is static)");
  verb->add_option("--events", o->events_out, "write events CSV time,n_before,heap,into");
  auto* trajectory = verb->add_option("--trajectory", o->trajectory_out,
                                      "write CSV t,heap,x,y,h,area at the first step past each multiple of --every (and FILE.png)");
  auto* every = verb->add_option("--every", o->every, "trajectory output interval");
  verb->add_option("--snapshots", o->snapshots_out,
                   "write top views (cells, apexes, velocities) at N0, N0/2, N0/4, N0/8 heaps into this folder");
  trajectory->needs(every);
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    const ConeModel model = model_from(o->model);
    require_positive(o->run.rtol, "--rtol");
    o->run.heights = parse_height_method(o->heights, "--heights");
    if (!o->trajectory_out.empty()) require_positive(o->every, "--every");
    std::vector<Cone> cones;
    if (!o->init.empty()) {
      cones = read_cones(o->init, model);
    } else if (o->heaps != 0) {
      if (o->seed < 0) throw InputError("--seed = " + std::to_string(o->seed) + ": must be non-negative");
      if (o->realisation < 0) throw InputError("--realisation = " + std::to_string(o->realisation) + ": must be non-negative");
      cones = initial_cones(o->heaps, parse_layout(o->layout, "--layout"), static_cast<std::uint64_t>(o->seed),
                            static_cast<std::uint64_t>(o->realisation), model);
    } else {
      throw InputError("give an initial state: --init FILE, or --heaps N --seed S");
    }
    CsvText trajectory_csv({"t", "heap", "x", "y", "h", "area"});
    double next_output = 0.0;
    StepObserver observer;
    if (!o->trajectory_out.empty()) {
      observer = [&](double t, const std::vector<HeapState>& state) {
        if (t < next_output) return;
        for (const auto& h : state) {
          trajectory_csv << t << static_cast<long long>(h.id) << h.cone.x << h.cone.y << h.cone.h << h.area;
          trajectory_csv.end_row();
        }
        while (next_output <= t) next_output += o->every;
      };
    }
    if (!o->snapshots_out.empty()) ensure_directory(o->snapshots_out, "--snapshots");
    const RunResult result = simulate_cones(cones, model, o->run, observer);
    if (!o->snapshots_out.empty()) write_snapshots(cones, model, o->run, o->snapshots_out);
    CsvText events_csv({"time", "n_before", "heap", "into"});
    nlohmann::json events = nlohmann::json::array();
    for (const auto& e : result.events) {
      events_csv << e.time << static_cast<long long>(e.n_before) << static_cast<long long>(e.heap)
                 << static_cast<long long>(e.into);
      events_csv.end_row();
      events.push_back({{"time", e.time}, {"n_before", e.n_before}, {"heap", e.heap}, {"into", e.into}});
    }
    if (!o->events_out.empty()) write_file_atomically(o->events_out, events_csv.text());
    if (!o->trajectory_out.empty()) {
      write_file_atomically(o->trajectory_out, trajectory_csv.text());
      const std::filesystem::path file(o->trajectory_out);
      render_figures("coarsen2d_trajectory", file.has_parent_path() ? file.parent_path() : ".", {{"name", file.stem().string()}});
    }
    nlohmann::json final_heaps = nlohmann::json::array();
    for (const auto& h : result.final_heaps) {
      final_heaps.push_back({{"id", h.id}, {"x", h.cone.x}, {"y", h.cone.y}, {"h", h.cone.h}, {"material", h.material}});
    }
    nlohmann::json j{{"events", events}, {"final_heaps", final_heaps}, {"t_final", result.t_final},
                     {"heaps_initial", cones.size()}, {"steps", result.steps}, {"rhs_evaluations", result.rhs_evaluations},
                     {"newton_iterations", result.newton_iterations}, {"max_material_drift", result.max_material_drift},
                     {"squeeze_merges", result.squeeze_merges},
                     {"rtol", o->run.rtol}, {"heights", to_string(o->run.heights)}, {"merge_distance", o->run.merge_distance}, {"wall_time_s", result.wall_time_s},
                     {"box", model.L}, {"bc", to_string(model.bc)}, {"tan_alpha", model.tan_alpha}, {"C", model.C}};
    std::ostringstream text;
    text << cones.size() << " heaps -> " << result.final_heaps.size() << " at t = " << result.t_final << " ("
         << result.events.size() << " merges, " << result.wall_time_s << " s)\n";
    report(o->json, j, text.str());
  });
}

std::string summary_text(const nlohmann::json& summary) {
  std::ostringstream text;
  text << summary["runs"] << " runs from N0 = " << summary["heaps"] << ": ";
  if (summary["exponent"].is_null()) text << "no fit (" << summary.value("exponent_note", "") << ")\n";
  else text << "tau_N ~ N^" << summary["exponent"] << ", 95 % interval " << summary["exponent_ci95"] << "\n";
  return text.str();
}

// An ensemble's raw records, statistics and figures into `dir`, and with shard 0 the top views of
// its realisation 0 (as thesis Fig. 4.12 e-h); returns the summary.
nlohmann::json write_ensemble_outputs(const EnsembleData& data, const std::filesystem::path& dir) {
  write_ensemble_raw<ConeEnsemble>(data, dir);
  const nlohmann::json summary = write_ensemble_statistics(data, dir);
  const EnsembleSpec& spec = data.spec;
  if (spec.shard_index == 0) {
    try {
      write_snapshots(initial_cones(spec.heaps, spec.layout, spec.seed, 0, spec.model), spec.model, spec.run, dir);
    } catch (const SolverError& e) {
      std::cerr << "warning: no snapshots of realisation 0: " << e.what() << "\n";
    }
  }
  return summary;
}

void add_ensemble(CLI::App& group) {
  struct Options {
    ModelOptions model;
    EnsembleSpec spec;
    long long seed = -1;
    std::string layout = "grid", shard = "0/1", fit_range = "3:49", out, heights = "index-reduced", resume;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("ensemble", "tau_N statistics over many realisations (thesis Fig. 4.13)");
  verb->add_option("--runs", o->spec.runs, "realisations R (required unless --resume)");
  verb->add_option("--heaps", o->spec.heaps, "initial heaps N0 (required unless --resume)");
  verb->add_option("--seed", o->seed, "seed; realisation k draws from its own stream of it (required unless --resume)");
  verb->add_option("--layout", o->layout, "grid (perturbed, N0 a square) or random")->capture_default_str();
  verb->add_option("--threads", o->spec.threads, "worker threads (0: all); results do not depend on it");
  verb->add_option("--shard", o->shard, "I/K: compute only realisations I, I+K, I+2K, ...")->capture_default_str();
  verb->add_option("--fit-range", o->fit_range, "NMIN:NMAX of the power-law fit")->capture_default_str();
  verb->add_option("--rtol", o->spec.run.rtol, "integrator relative tolerance")->capture_default_str();
  verb->add_option("--heights", o->heights, "index-reduced (heights in the ODE) or newton (solved per right-hand side)")
      ->capture_default_str();
  add_model_options(verb, o->model);
  verb->add_option("--out", o->out, "output folder (required unless --resume); finished batches go to OUT/partial/ as the run goes");
  verb->add_option("--resume", o->resume, "continue the interrupted ensemble in this folder (its experiment is read from it)");
  verb->add_flag("--json", o->json, "print summary.json on stdout");
  verb->callback([o, verb] {
    if (!o->resume.empty()) {
      require_only_run_options(*verb, o->resume);
      BatchJournal journal = BatchJournal::resume(o->resume);
      EnsembleSpec spec = ensemble_spec<ConeEnsemble>(journal.experiment(), std::filesystem::path(o->resume) / "partial" / "journal.json");
      spec.threads = o->spec.threads;
      const EnsembleData data = run_ensemble<ConeEnsemble>(spec, &journal);
      const nlohmann::json summary = write_ensemble_outputs(data, o->resume);
      journal.remove();
      report(o->json, summary, summary_text(summary));
      return;
    }
    for (const char* name : {"--runs", "--heaps", "--seed", "--out"}) {
      if (verb->count(name) == 0) throw InputError(std::string(name) + " is required (or --resume DIR)");
    }
    EnsembleSpec spec = o->spec;
    spec.model = model_from(o->model);
    if (spec.runs < 1) throw InputError("--runs = " + std::to_string(spec.runs) + ": need at least 1");
    if (o->seed < 0) throw InputError("--seed = " + std::to_string(o->seed) + ": must be non-negative");
    spec.seed = static_cast<std::uint64_t>(o->seed);
    spec.layout = parse_layout(o->layout, "--layout");
    require_positive(spec.run.rtol, "--rtol");
    spec.run.heights = parse_height_method(o->heights, "--heights");
    std::tie(spec.shard_index, spec.shard_count) = parse_shard(o->shard);
    std::tie(spec.fit_min, spec.fit_max) = parse_integer_pair(o->fit_range, ':', "--fit-range");
    if (spec.fit_min < 2 || spec.fit_max <= spec.fit_min) {
      throw InputError("--fit-range '" + o->fit_range + "': need 2 <= NMIN < NMAX");
    }
    initial_cones(spec.heaps, spec.layout, spec.seed, 0, spec.model);  // checks N0 before the long run
    ensure_directory(o->out, "--out");
    BatchJournal journal = start_journal<ConeEnsemble>(o->out, spec);
    const EnsembleData data = run_ensemble<ConeEnsemble>(spec, &journal);
    const nlohmann::json summary = write_ensemble_outputs(data, o->out);
    journal.remove();
    report(o->json, summary, summary_text(summary));
  });
}

void add_combine(CLI::App& group) {
  struct Options {
    std::vector<std::string> dirs;
    std::string out;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("combine", "merge ensemble shard folders into one experiment");
  verb->add_option("dirs", o->dirs, "shard folders written by ensemble --shard I/K")->required();
  verb->add_option("--out", o->out, "output folder")->required();
  verb->add_flag("--json", o->json, "print summary.json on stdout");
  verb->callback([o] {
    std::vector<std::filesystem::path> dirs(o->dirs.begin(), o->dirs.end());
    const EnsembleData data = combine_shards<ConeEnsemble>(dirs);
    ensure_directory(o->out, "--out");
    write_ensemble_raw<ConeEnsemble>(data, o->out);
    const nlohmann::json summary = write_ensemble_statistics(data, o->out);
    for (const auto& dir : dirs) {
      if (!std::filesystem::exists(dir / "snapshot_heaps.csv")) continue;
      for (const char* table : {"snapshot_cells.csv", "snapshot_heaps.csv"}) {
        std::filesystem::copy_file(dir / table, std::filesystem::path(o->out) / table,
                                   std::filesystem::copy_options::overwrite_existing);
      }
      render_figures("coarsen2d_snapshots", o->out, {{"box", format_double(data.spec.model.L)}});
      break;
    }
    report(o->json, summary, summary_text(summary));
  });
}

}  // namespace

void add_coarsen2d_commands(CLI::App& app) {
  auto* group = app.add_subcommand("coarsen2d", "2D cone coarsening model (thesis section 4.8): cells on CGAL's Apollonius graph");
  group->require_subcommand(1);
  add_cells(*group);
  add_run(*group);
  add_ensemble(*group);
  add_combine(*group);
  add_coarsen2d_work_precision_command(*group);
}

}  // namespace nvs::cli
