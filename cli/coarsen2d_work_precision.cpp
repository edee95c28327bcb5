// `nvs coarsen2d work-precision --out DIR`: the 2D cone model's cell integrals and merge times
// against their cost (coarsen2d/work_precision.hpp). Writes cells_work_precision.csv,
// merge_work_precision.csv and coarsen2d_work_precision.png / .svg.
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "coarsen2d/work_precision.hpp"
#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/figures.hpp"

#include <chrono>
#include <filesystem>
#include <memory>

namespace nvs::cli {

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
    ensure_directory(o->out, "--out");
    const auto start = std::chrono::steady_clock::now();
    const coarsen2d::ConeWorkPrecision study =
        coarsen2d::cone_work_precision(o->cell_heaps, o->heaps, static_cast<std::uint64_t>(o->seed));

    CsvText cells_csv({"quadrature_points", "quadrature_tolerance", "max_relative_error", "seconds_per_call"});
    nlohmann::json cell_rows = nlohmann::json::array();
    for (const auto& r : study.cells) {
      cells_csv << static_cast<long long>(r.quadrature_points) << r.quadrature_tolerance << r.max_relative_error
                << r.seconds_per_call;
      cells_csv.end_row();
      cell_rows.push_back({{"quadrature_points", r.quadrature_points}, {"quadrature_tolerance", r.quadrature_tolerance},
                           {"max_relative_error", r.max_relative_error}, {"seconds_per_call", r.seconds_per_call}});
    }
    CsvText merge_csv({"heights", "quadrature_points", "rtol", "max_relative_error", "wall_time_s", "steps",
                       "rhs_evaluations", "matching_merges"});
    nlohmann::json merge_rows = nlohmann::json::array();
    for (const auto& r : study.merges) {
      merge_csv << coarsen2d::to_string(r.heights) << static_cast<long long>(r.quadrature_points) << r.rtol
                << r.max_relative_error << r.wall_time_s << r.steps << r.rhs_evaluations
                << static_cast<long long>(r.matching_merges);
      merge_csv.end_row();
      merge_rows.push_back({{"heights", coarsen2d::to_string(r.heights)}, {"quadrature_points", r.quadrature_points},
                            {"rtol", r.rtol}, {"max_relative_error", r.max_relative_error},
                            {"wall_time_s", r.wall_time_s}, {"matching_merges", r.matching_merges}});
    }

    const std::filesystem::path dir(o->out);
    write_file_atomically(dir / "cells_work_precision.csv", cells_csv.text());
    write_file_atomically(dir / "merge_work_precision.csv", merge_csv.text());
    render_figures("coarsen2d_work_precision", dir);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report(o->json,
           {{"cells", cell_rows}, {"merges", merge_rows}, {"cell_heaps", o->cell_heaps}, {"heaps", o->heaps},
            {"reference_merges", study.reference_merges},
            {"reference_newton_difference", study.reference_newton_difference},
            {"reference_newton_matching_merges", study.reference_newton_matching_merges}, {"out", o->out},
            {"wall_time_s", wall}},
           "wrote " + (dir / "cells_work_precision.csv").string() + " and " + (dir / "merge_work_precision.csv").string() + "\n");
  });
}

}  // namespace nvs::cli
