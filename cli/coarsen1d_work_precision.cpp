// `nvs coarsen1d work-precision`: error in merge times against wall time and right-hand-side
// evaluations for every integrator over rtol 1e-3 .. 1e-10 (coarsen1d/work_precision.hpp).
#include "cli/coarsen1d_options.hpp"
#include "cli/commands.hpp"
#include "coarsen1d/work_precision.hpp"
#include "common/atomic_file.hpp"

#include <memory>
#include <sstream>

namespace nvs::cli {

void add_work_precision_command(CLI::App& group) {
  struct Options {
    WorkPrecisionSpec spec;
    std::string bc = "periodic";
    std::string out;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("work-precision", "integrator error against cost, with a 1e-13 reference");
  verb->add_option("--out", o->out, "output folder")->required();
  verb->add_option("--realisations", o->spec.realisations, "realisations in the test set")->capture_default_str();
  verb->add_option("--heaps", o->spec.heaps, "N0 of each realisation")->capture_default_str();
  verb->add_option("--seed", o->spec.seed, "seed of the test set")->capture_default_str();
  verb->add_option("--bc", o->bc, "periodic or walls")->capture_default_str();
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    if (o->spec.realisations < 2) throw InputError("--realisations = " + std::to_string(o->spec.realisations) + ": need at least 2");
    if (o->spec.heaps < 2) throw InputError("--heaps = " + std::to_string(o->spec.heaps) + ": need at least 2");
    o->spec.boundary = parse_boundary(o->bc, "--bc");
    ensure_directory(o->out, "--out");
    const WorkPrecisionResult result = run_work_precision(o->spec);
    const nlohmann::json out = write_work_precision(result, o->spec, o->out);
    std::ostringstream text;
    text << "coarsen1d work-precision: references agree to " << result.reference_disagreement
         << "; tau_N error threshold " << result.recommendation["threshold_rel_error_tau"].get<double>() << "\n";
    for (const auto& row : result.rows) {
      text << "  " << to_string(row.integrator) << " rtol " << row.rtol << ": max rel error " << row.max_rel_error
           << ", tau_N error " << row.max_rel_error_tau << ", " << row.wall_time_s << " s, " << row.rhs_evals
           << " rhs\n";
    }
    report(o->json, out, text.str());
  });
}

}  // namespace nvs::cli
