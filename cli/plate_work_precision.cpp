// `nvs plate work-precision --out DIR`: the deflection series' error against its cost
// (plate_mechanics/work_precision.hpp). Writes work_precision.csv
// (case,tol,w,error_estimate,true_error,terms,time_per_evaluation_s) and the figure
// plate_work_precision.png / .svg.
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/figures.hpp"
#include "plate_mechanics/work_precision.hpp"

#include <chrono>
#include <filesystem>
#include <memory>

namespace nvs::cli {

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
    const auto start = std::chrono::steady_clock::now();
    CsvText csv({"case", "tol", "w", "error_estimate", "true_error", "terms", "time_per_evaluation_s"});
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& r : plate::deflection_work_precision()) {
      csv << r.case_name << r.tol << r.w << r.error_estimate << r.true_error << r.terms << r.time_per_evaluation_s;
      csv.end_row();
      rows.push_back({{"case", r.case_name}, {"tol", r.tol}, {"error_estimate", r.error_estimate}, {"true_error", r.true_error},
                      {"reference_error_bound", r.reference_error_bound}, {"terms", r.terms},
                      {"time_per_evaluation_s", r.time_per_evaluation_s}});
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
