// `nvs chladni work-precision --out DIR`: error of the trajectory predictions against their cost.
// An n x n grid on the upper-right quarter of the thesis's plate (2x2 mode, 0.62 m, 50 Hz,
// Gamma = 0.91, 5 s), under the averaged and the full equations, by both integrators at rtol
// 1e-3 ... 1e-11. The error is the largest position error against a reference at rtol 1e-13 by
// gsl-rk8pd; the same reference by cvode-adams is reported, bounding the reference's own error.
// Writes work_precision.csv (method,integrator,rtol,max_position_error_m,wall_time_s,steps,
// rhs_evaluations) and chladni_work_precision.png / .svg.
#include "chladni_theory/trajectory_prediction.hpp"
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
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

using namespace nvs::chladni;

constexpr double reference_rtol = 1e-13;

double max_position_error(const Prediction& a, const Prediction& b) {
  double largest = 0.0;
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    largest = std::max(largest, std::hypot(a.positions[i].x - b.positions[i].x, a.positions[i].y - b.positions[i].y));
  }
  return largest;
}

}  // namespace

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
    const PlateMode mode;  // the thesis's Fig. 6.5 set-up
    const auto starts = grid_start_points(mode, o->grid, true);
    CsvText csv({"method", "integrator", "rtol", "max_position_error_m", "wall_time_s", "steps", "rhs_evaluations"});
    nlohmann::json rows = nlohmann::json::array(), references = nlohmann::json::object();
    const auto start = std::chrono::steady_clock::now();
    for (PredictMethod method : {PredictMethod::averaged, PredictMethod::full}) {
      PredictOptions base;
      base.method = method;
      base.threads = o->threads;
      base.rtol = reference_rtol;
      const Prediction reference = predict_positions(mode, starts, base);
      PredictOptions second = base;
      second.integrator = TrajectoryIntegrator::cvode_adams;
      references[to_string(method)] = {{"rk8pd_vs_cvode_adams_at_1e-13_m", max_position_error(reference,
                                                                                              predict_positions(mode, starts, second))}};
      for (TrajectoryIntegrator integrator : {TrajectoryIntegrator::gsl_rk8pd, TrajectoryIntegrator::cvode_adams}) {
        for (int e = 3; e <= 11; ++e) {
          PredictOptions options = base;
          options.integrator = integrator;
          options.rtol = std::pow(10.0, -e);
          const auto t0 = std::chrono::steady_clock::now();
          const Prediction p = predict_positions(mode, starts, options);
          const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const double error = max_position_error(p, reference);
          csv << to_string(method) << to_string(integrator) << options.rtol << error << wall << p.steps << p.rhs_evaluations;
          csv.end_row();
          rows.push_back({{"method", to_string(method)}, {"integrator", to_string(integrator)}, {"rtol", options.rtol},
                          {"max_position_error_m", error}, {"wall_time_s", wall}, {"steps", p.steps}});
        }
      }
    }
    const std::filesystem::path dir(o->out);
    write_file_atomically(dir / "work_precision.csv", csv.text());
    render_figures("chladni_work_precision", dir);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report(o->json, {{"rows", rows}, {"references", references}, {"particles", starts.size()}, {"out", o->out},
                     {"wall_time_s", wall}},
           "wrote " + (dir / "work_precision.csv").string() + "\n");
  });
}

}  // namespace nvs::cli
