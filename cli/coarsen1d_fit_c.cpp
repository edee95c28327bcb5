// `nvs coarsen1d fit-c`: the mobility constant C of eq. 4.1 and its standard error from peak
// trajectories (thesis Fig. 4.7), by regressing dx/dt (local quadratic fits) on
// (l - r)/(l^2 + r^2) through the origin; see coarsen1d/fit_c.hpp for the method. Prints C, its
// standard error, samples, heaps, R^2 and where the valleys came from (JSON on stdout with --json).
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "coarsen1d/fit_c.hpp"

#include <chrono>
#include <memory>
#include <string>

namespace nvs::cli {

namespace {

struct FitCArgs {
  std::string peaks;
  std::string bc = "periodic";
  double length = 1.0;
  double tan_alpha = coarsen1d::ModelParams{}.tan_alpha;
  int half_window = coarsen1d::FitCOptions{}.half_window;
  bool json = false;
};

void run_fit_c(const FitCArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  coarsen1d::FitCOptions options;
  options.boundary = coarsen1d::parse_boundary(args.bc, "--bc");
  require_positive(args.length, "--length");
  require_positive(args.tan_alpha, "--tan-alpha");
  options.length = args.length;
  options.tan_alpha = args.tan_alpha;
  if (args.half_window < 1) {
    throw InputError("--half-window = " + std::to_string(args.half_window) + ": must be at least 1");
  }
  options.half_window = args.half_window;
  const coarsen1d::FitCResult fit = coarsen1d::fit_c(args.peaks, options);
  const double wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const nlohmann::json result = {
      {"peaks", args.peaks},
      {"bc", coarsen1d::to_string(options.boundary)},
      {"length", options.length},
      {"tan_alpha", options.tan_alpha},
      {"C", fit.C},
      {"C_stderr", fit.C_stderr},
      {"samples", fit.samples},
      {"heaps", fit.heaps},
      {"r_squared", fit.r_squared},
      {"valleys", coarsen1d::to_string(fit.valleys)},
      {"derivative", "local quadratic, centred window of " + std::to_string(fit.window) + " samples"},
      {"window", fit.window},
      {"rows", fit.rows},
      {"skipped_zero_slope", fit.skipped_slope},
      {"skipped_no_window", fit.skipped_window},
      {"wall_time_s", wall_time_s},
  };
  std::string text = "C = " + format_double(fit.C) + " +- " + format_double(fit.C_stderr) + " (standard error) from " +
                     std::to_string(fit.samples) + " samples of " + std::to_string(fit.heaps) +
                     " heaps, R^2 = " + format_double(fit.r_squared) + "\n" +
                     "  valleys: " + coarsen1d::to_string(fit.valleys) + "; dx/dt: local quadratic over " +
                     std::to_string(fit.window) + " samples; skipped " + std::to_string(fit.skipped_slope) +
                     " rows with a zero slope length, " + std::to_string(fit.skipped_window) +
                     " without a full window inside one landscape\n";
  if (fit.valleys == coarsen1d::ValleySource::midpoints) {
    text += "  note: no z or l,r columns, so valleys were placed midway between peaks (exact only for equal heights)\n";
  }
  report(args.json, result, text);
}

}  // namespace

void add_coarsen1d_fit_c_command(CLI::App& coarsen1d) {
  auto args = std::make_shared<FitCArgs>();
  CLI::App* sub = coarsen1d.add_subcommand(
      "fit-c", "Fit the mobility constant C of eq. 4.1 from peak trajectories (thesis Fig. 4.7)");
  sub->add_option("--peaks", args->peaks,
                  "CSV with header t,heap,x[,z][,l,r]: one row per heap per frame")
      ->required();
  sub->add_option("--bc", args->bc, "boundary: periodic (ring of length L) or walls (at 0 and L)")
      ->capture_default_str();
  sub->add_option("--length", args->length, "L: ring length or distance between the walls [m]")
      ->capture_default_str();
  sub->add_option("--tan-alpha", args->tan_alpha, "tan of the slope angle, for the valleys of eq. 4.3")
      ->capture_default_str();
  sub->add_option("--half-window", args->half_window,
                  "w: dx/dt from a least-squares quadratic over 2 w + 1 consecutive samples (widen for noisy data)")
      ->capture_default_str();
  sub->add_flag("--json", args->json, "print one JSON object on stdout");
  sub->callback([args] { run_fit_c(*args); });
}

}  // namespace nvs::cli
