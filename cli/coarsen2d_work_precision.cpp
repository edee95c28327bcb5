// `nvs coarsen2d work-precision --out DIR`: error of the 2D cone model against its cost.
//   Cell integrals: the cells of a random N-heap state (default 100) by Gauss-Legendre rules of
//   4 ... 24 points per arc piece and partition tolerances 1e-6 ... 1e-15, against a reference of
//   32 points at 1e-16. The error of one heap is the largest of the relative errors of its area,
//   I3 and material and of |(Ic, Is)| against I3 / sqrt(area) (Ic, Is vanish in symmetric cells);
//   the table gives the largest over the heaps, with the time per cone_cells call.
//   Merge times: one realisation (grid, default N0 = 25) with each height method at rtol
//   1e-4 ... 1e-11, and with 8 and 12 quadrature points at rtol 1e-10, against a reference by the
//   index-reduced method at rtol 1e-12 with 16 points; its own uncertainty is reported as its
//   difference from the Newton method at the same tolerance. Errors are compared over the leading
//   merges that match the reference's (same heap into the same heap).
// Writes cells_work_precision.csv, merge_work_precision.csv and coarsen2d_work_precision.png / .svg.
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "coarsen2d/cell_integrals.hpp"
#include "coarsen2d/cone_dynamics.hpp"
#include "coarsen2d/initial_cones.hpp"
#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/figures.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>

namespace nvs::cli {

namespace {

using namespace nvs::coarsen2d;

constexpr int reference_points = 32;
constexpr double reference_tolerance = 1e-16;
constexpr double reference_rtol = 1e-12;
constexpr double min_timing_seconds = 0.1;

double cell_error(const CellIntegrals& c, const CellIntegrals& reference) {
  const double scale = reference.I3 / std::sqrt(reference.area);
  return std::max({std::abs(c.area - reference.area) / reference.area, std::abs(c.I3 - reference.I3) / reference.I3,
                   std::abs(c.material - reference.material) / reference.material,
                   std::hypot(c.Ic - reference.Ic, c.Is - reference.Is) / scale});
}

struct MergeComparison {
  double max_relative_error = 0.0;
  int matching = 0;
};

MergeComparison compare_merges(const RunResult& run, const RunResult& reference) {
  MergeComparison c;
  for (std::size_t k = 0; k < run.events.size() && k < reference.events.size(); ++k) {
    const MergeEvent &a = run.events[k], &b = reference.events[k];
    if (a.heap != b.heap || a.into != b.into) break;
    c.max_relative_error = std::max(c.max_relative_error, std::abs(a.time - b.time) / b.time);
    ++c.matching;
  }
  return c;
}

}  // namespace

void add_coarsen2d_work_precision_command(CLI::App& group) {
  struct Options {
    std::string out;
    int cell_heaps = 100, heaps = 25;
    long long seed = 1;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("work-precision", "cell integrals and merge times: error against run time");
  verb->add_option("--out", o->out, "output folder")->required();
  verb->add_option("--cell-heaps", o->cell_heaps, "heaps of the random state whose cells are integrated")->capture_default_str();
  verb->add_option("--heaps", o->heaps, "N0 of the realisation whose merge times are compared (a square)")->capture_default_str();
  verb->add_option("--seed", o->seed, "seed of both states")->capture_default_str();
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    if (o->seed < 0) throw InputError("--seed = " + std::to_string(o->seed) + ": must be non-negative");
    if (o->cell_heaps < 1) throw InputError("--cell-heaps = " + std::to_string(o->cell_heaps) + ": need at least 1");
    const auto seed = static_cast<std::uint64_t>(o->seed);
    const ConeModel model;
    const std::vector<Cone> cell_state = initial_cones(o->cell_heaps, Layout::random, seed, 0, model);
    const std::vector<Cone> run_state = initial_cones(o->heaps, Layout::grid, seed, 0, model);
    ensure_directory(o->out, "--out");
    const auto start = std::chrono::steady_clock::now();

    CsvText cells_csv({"quadrature_points", "quadrature_tolerance", "max_relative_error", "seconds_per_call"});
    nlohmann::json cell_rows = nlohmann::json::array();
    const auto reference_cells = cone_cells(cell_state, model, {reference_points, reference_tolerance});
    for (const double tolerance : {1e-6, 1e-9, 1e-12, 1e-15}) {
      for (const int points : {4, 6, 8, 12, 16, 24}) {
        const CellOptions options{points, tolerance};
        std::vector<CellIntegrals> cells;
        long calls = 0;
        const auto t0 = std::chrono::steady_clock::now();
        double elapsed = 0.0;
        do {
          cells = cone_cells(cell_state, model, options);
          ++calls;
          elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        } while (elapsed < min_timing_seconds);
        double error = 0.0;
        for (std::size_t i = 0; i < cells.size(); ++i) {
          if (!reference_cells[i].hidden) error = std::max(error, cell_error(cells[i], reference_cells[i]));
        }
        const double per_call = elapsed / static_cast<double>(calls);
        cells_csv << static_cast<long long>(points) << tolerance << error << per_call;
        cells_csv.end_row();
        cell_rows.push_back({{"quadrature_points", points}, {"quadrature_tolerance", tolerance},
                             {"max_relative_error", error}, {"seconds_per_call", per_call}});
      }
    }

    CsvText merge_csv({"heights", "quadrature_points", "rtol", "max_relative_error", "wall_time_s", "steps",
                       "rhs_evaluations", "matching_merges"});
    nlohmann::json merge_rows = nlohmann::json::array();
    RunOptions reference_options;
    reference_options.rtol = reference_rtol;
    const RunResult reference = simulate_cones(run_state, model, reference_options);
    RunOptions check_options = reference_options;
    check_options.heights = HeightMethod::newton;
    const MergeComparison reference_check = compare_merges(simulate_cones(run_state, model, check_options), reference);
    auto row = [&](const RunOptions& options) {
      const RunResult r = simulate_cones(run_state, model, options);
      const MergeComparison c = compare_merges(r, reference);
      merge_csv << to_string(options.heights) << static_cast<long long>(options.cells.quadrature_points) << options.rtol << c.max_relative_error
                << r.wall_time_s << r.steps << r.rhs_evaluations << static_cast<long long>(c.matching);
      merge_csv.end_row();
      merge_rows.push_back({{"heights", to_string(options.heights)}, {"quadrature_points", options.cells.quadrature_points},
                            {"rtol", options.rtol}, {"max_relative_error", c.max_relative_error},
                            {"wall_time_s", r.wall_time_s}, {"matching_merges", c.matching}});
    };
    for (const HeightMethod method : {HeightMethod::index_reduced, HeightMethod::newton}) {
      for (int e = 4; e <= 11; ++e) {
        RunOptions options;
        options.heights = method;
        options.rtol = std::pow(10.0, -e);
        row(options);
      }
    }
    for (const int points : {8, 12}) {
      RunOptions options;
      options.rtol = 1e-10;
      options.cells.quadrature_points = points;
      row(options);
    }

    const std::filesystem::path dir(o->out);
    write_file_atomically(dir / "cells_work_precision.csv", cells_csv.text());
    write_file_atomically(dir / "merge_work_precision.csv", merge_csv.text());
    render_figures("coarsen2d_work_precision", dir);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report(o->json,
           {{"cells", cell_rows}, {"merges", merge_rows}, {"cell_heaps", o->cell_heaps}, {"heaps", o->heaps},
            {"reference_merges", reference.events.size()},
            {"reference_newton_difference", reference_check.max_relative_error},
            {"reference_newton_matching_merges", reference_check.matching}, {"out", o->out}, {"wall_time_s", wall}},
           "wrote " + (dir / "cells_work_precision.csv").string() + " and " + (dir / "merge_work_precision.csv").string() + "\n");
  });
}

}  // namespace nvs::cli
