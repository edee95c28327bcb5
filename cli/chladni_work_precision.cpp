// `nvs chladni work-precision --out DIR`: the trajectory predictions' position error against their
// cost (chladni_theory/work_precision.hpp). Writes work_precision.csv (method, integrator, rtol,
// max_position_error_m, wall_time_s, steps, rhs_evaluations) and chladni_work_precision.png / .svg.
#include "chladni_theory/work_precision.hpp"
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/figures.hpp"

#include <chrono>
#include <filesystem>
#include <memory>

namespace nvs::cli {

void add_chladni_work_precision_command(CLI::App& group) {
  struct Options {
    std::string out;
    int grid = 6;
    unsigned threads = 0;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("work-precision", "trajectory predictions: position error against run time");
  verb->add_option("--out", o->out, "output folder")->required();
  verb->add_option("--grid", o->grid, "n x n particles on the upper-right quarter")->capture_default_str();
  verb->add_option("--threads", o->threads, "worker threads (0: all)");
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    ensure_directory(o->out, "--out");
    const auto start = std::chrono::steady_clock::now();
    const chladni::TrajectoryPrecision study = chladni::trajectory_work_precision(o->grid, o->threads);
    CsvText csv({"method", "integrator", "rtol", "max_position_error_m", "wall_time_s", "steps", "rhs_evaluations"});
    nlohmann::json rows = nlohmann::json::array(), references = nlohmann::json::object();
    for (const auto& [method, distance] : study.reference_disagreement_m) {
      references[method] = {{"rk8pd_vs_cvode_adams_at_1e-13_m", distance}};
    }
    for (const auto& r : study.rows) {
      csv << to_string(r.method) << to_string(r.integrator) << r.rtol << r.max_position_error_m << r.wall_time_s << r.steps
          << r.rhs_evaluations;
      csv.end_row();
      rows.push_back({{"method", to_string(r.method)}, {"integrator", to_string(r.integrator)}, {"rtol", r.rtol},
                      {"max_position_error_m", r.max_position_error_m}, {"wall_time_s", r.wall_time_s}, {"steps", r.steps}});
    }
    const std::filesystem::path dir(o->out);
    write_file_atomically(dir / "work_precision.csv", csv.text());
    render_figures("chladni_work_precision", dir);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report(o->json, {{"rows", rows}, {"references", references}, {"particles", study.particles}, {"out", o->out},
                     {"wall_time_s", wall}},
           "wrote " + (dir / "work_precision.csv").string() + "\n");
  });
}

}  // namespace nvs::cli
