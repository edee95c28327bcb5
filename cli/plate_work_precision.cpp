// `nvs plate work-precision --out DIR`: error of the deflection series against its cost. For a
// plate, a stressed plate and a membrane, each at the centre and at an off-centre point, the series
// is evaluated at tolerances 1e-2 ... 1e-14; the true error is measured against an evaluation at
// 1e-15 (whose own bound is reported). Writes work_precision.csv
// (case,tol,w,error_estimate,true_error,terms,time_per_evaluation_s) and the figure
// plate_work_precision.png / .svg.
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/figures.hpp"
#include "plate_mechanics/deflection.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>

namespace nvs::cli {

namespace {

using namespace nvs::plate;

constexpr double reference_tol = 1e-15;
constexpr double min_timing_s = 0.02;  // repeat each evaluation until this much time has passed

struct Case {
  std::string name;
  StaticLoadCase load;
  double x, y;
};

}  // namespace

void add_plate_work_precision_command(CLI::App& group) {
  struct Options {
    std::string out;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("work-precision", "deflection series: error bound and true error against run time");
  verb->add_option("--out", o->out, "output folder")->required();
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    ensure_directory(o->out, "--out");
    const std::vector<Case> cases{
        {"plate-centre", {1.0, 1.0, 1.0, 0.0, 1.0}, 0.5, 0.5},
        {"plate-offcentre", {1.0, 1.0, 1.0, 0.0, 1.0}, 0.3, 0.71},
        {"stressed-plate-centre", {1.0, 1.0, 1.0, 100.0, 1.0}, 0.5, 0.5},
        {"membrane-centre", {1.0, 1.0, 0.0, 1.0, 1.0}, 0.5, 0.5},
        {"membrane-offcentre", {1.0, 1.0, 0.0, 1.0, 1.0}, 0.3, 0.71},
    };
    CsvText csv({"case", "tol", "w", "error_estimate", "true_error", "terms", "time_per_evaluation_s"});
    nlohmann::json rows = nlohmann::json::array();
    const auto start = std::chrono::steady_clock::now();
    for (const auto& c : cases) {
      const SeriesDeflection reference = series_deflection(c.load, c.x, c.y, reference_tol);
      for (int e = 2; e <= 14; ++e) {
        const double tol = std::pow(10.0, -e);
        SeriesDeflection d;
        int repeats = 0;
        const auto t0 = std::chrono::steady_clock::now();
        double elapsed = 0.0;
        do {
          d = series_deflection(c.load, c.x, c.y, tol);
          ++repeats;
          elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        } while (elapsed < min_timing_s);
        const double true_error = std::abs(d.w - reference.w);
        csv << c.name << tol << d.w << d.error_estimate << true_error << static_cast<long long>(d.terms)
            << elapsed / repeats;
        csv.end_row();
        rows.push_back({{"case", c.name}, {"tol", tol}, {"error_estimate", d.error_estimate}, {"true_error", true_error},
                        {"reference_error_bound", reference.error_estimate}, {"terms", d.terms},
                        {"time_per_evaluation_s", elapsed / repeats}});
      }
    }
    const std::filesystem::path dir(o->out);
    write_file_atomically(dir / "work_precision.csv", csv.text());
    render_figures("plate_work_precision", dir);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report(o->json, {{"rows", rows}, {"out", o->out}, {"wall_time_s", wall}},
           "wrote " + (dir / "work_precision.csv").string() + "\n");
  });
}

}  // namespace nvs::cli
