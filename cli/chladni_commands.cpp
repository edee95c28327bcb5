// `nvs chladni ...`: the theory side of Chladni patterns (thesis chapters 5 and 6;
// docs/design.md section 7). Verbs: field (cycle-averaged acceleration of eq. 6.6, at a point or on a
// grid with the Fig. 6.4 figure), predict (positions after a time, Fig. 6.5), numbers (Gamma, B,
// response time, boundary layer), plate-flow (eq. 2.32-2.34), work-precision (trajectory error
// against cost).
#include "chladni_theory/averaged_acceleration.hpp"
#include "chladni_theory/dimensionless_numbers.hpp"
#include "chladni_theory/plate_driven_flow.hpp"
#include "chladni_theory/trajectory_prediction.hpp"
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "common/elapsed.hpp"
#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/figures.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <sstream>

namespace nvs::cli {

namespace {

using namespace nvs::chladni;
namespace fs = std::filesystem;

// Quadrature tolerance of the numerical cycle average that checks eq. 6.6.
constexpr double check_average_rel_tol = 1e-10;

void add_mode_options(CLI::App* verb, PlateMode& mode, bool& allow_above_1) {
  verb->add_option("--k", mode.k, "half-wavelengths along x")->required();
  verb->add_option("--l", mode.l, "half-wavelengths along y")->required();
  verb->add_option("--Lx", mode.Lx, "plate side along x (m)")->required();
  verb->add_option("--Ly", mode.Ly, "plate side along y (m)")->required();
  verb->add_option("--f", mode.f, "frequency (Hz)")->required();
  verb->add_option("--gamma", mode.gamma, "dimensionless acceleration a omega^2 / g")->required();
  verb->add_flag("--allow-gamma-above-1", allow_above_1,
                 "compute even for Gamma >= 1, where the theory does not hold (prints a warning)");
}

nlohmann::json mode_json(const PlateMode& m) {
  return {{"k", m.k}, {"l", m.l}, {"Lx", m.Lx}, {"Ly", m.Ly}, {"f", m.f}, {"gamma", m.gamma},
          {"amplitude_m", m.amplitude()}, {"omega", m.omega()}};
}

bool parse_region(const std::string& region) {
  if (region == "upper-right") return true;
  if (region == "full") return false;
  throw InputError("--region = " + region + ": must be upper-right or full");
}

// FILE.csv -> the figure's base name FILE (the script adds .png and .svg).
std::pair<fs::path, std::string> figure_target(const fs::path& csv) {
  return {csv.has_parent_path() ? csv.parent_path() : fs::path("."), csv.stem().string()};
}

void add_field(CLI::App& group) {
  struct Options {
    PlateMode mode;
    bool allow_above_1 = false;
    double x = NAN, y = NAN;
    int grid = -1;  // -1: not given
    std::string out, region = "upper-right";
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("field", "cycle-averaged horizontal acceleration (eq. 6.6) at a point or on a grid");
  add_mode_options(verb, o->mode, o->allow_above_1);
  auto* x = verb->add_option("--x", o->x, "point (m)");
  auto* y = verb->add_option("--y", o->y, "point (m)");
  auto* grid = verb->add_option("--grid", o->grid, "N x N cell centres over the region");
  auto* out = verb->add_option("--out", o->out, "grid CSV x,y,ax,ay,magnitude (and FILE.png / FILE.svg)");
  verb->add_option("--region", o->region, "grid region: upper-right quarter (Fig. 6.4) or full plate")->capture_default_str();
  x->needs(y);
  y->needs(x);
  grid->needs(out);
  out->needs(grid);
  x->excludes(grid);
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    validate_mode(o->mode, "");
    require_sub_g(o->mode, o->allow_above_1, "the cycle-averaged field of eq. 6.6");
    const auto start = std::chrono::steady_clock::now();
    if (o->grid == -1 && std::isnan(o->x)) throw InputError("give a point (--x X --y Y) or a grid (--grid N --out FILE.csv)");
    if (!std::isnan(o->x)) {
      validate_start_points(o->mode, {{o->x, o->y}}, "--x/--y");
      const Acceleration a = averaged_acceleration(o->mode, o->x, o->y);
      const NumericalAverage check = numerically_averaged_acceleration(o->mode, o->x, o->y, check_average_rel_tol);
      nlohmann::json j{{"ax", a.ax}, {"ay", a.ay}, {"ax_numerical", check.value.ax}, {"ay_numerical", check.value.ay},
                       {"x", o->x}, {"y", o->y}, {"mode", mode_json(o->mode)}, {"wall_time_s", seconds_since(start)}};
      report(o->json, j, "<a> = (" + format_double(a.ax) + ", " + format_double(a.ay) + ") m/s^2\n");
      return;
    }
    const auto points = grid_start_points(o->mode, o->grid, parse_region(o->region));
    CsvText csv({"x", "y", "ax", "ay", "magnitude"});
    double largest = 0.0, largest_difference = 0.0;
    for (const auto& p : points) {
      const Acceleration a = averaged_acceleration(o->mode, p.x, p.y);
      const NumericalAverage check = numerically_averaged_acceleration(o->mode, p.x, p.y, check_average_rel_tol);
      const double magnitude = std::hypot(a.ax, a.ay);
      largest = std::max(largest, magnitude);
      largest_difference = std::max(largest_difference, std::hypot(a.ax - check.value.ax, a.ay - check.value.ay));
      csv << p.x << p.y << a.ax << a.ay << magnitude;
      csv.end_row();
    }
    write_file_atomically(o->out, csv.text());
    const auto [dir, name] = figure_target(o->out);
    const bool figure = render_figures("chladni_field", dir, {{"name", name}});
    nlohmann::json j{{"points", points.size()}, {"region", o->region}, {"out", o->out}, {"max_magnitude", largest},
                     {"max_rel_difference_numerical", largest > 0.0 ? largest_difference / largest : 0.0},
                     {"figure", figure ? (dir / (name + ".png")).string() : ""}, {"mode", mode_json(o->mode)},
                     {"wall_time_s", seconds_since(start)}};
    report(o->json, j, "wrote " + o->out + " (" + std::to_string(points.size()) + " points)\n");
  });
}

std::vector<StartPoint> read_start_points(const std::string& path) {
  const CsvTable table = read_numeric_csv(path, {"x", "y"});
  std::vector<StartPoint> starts;
  for (const auto& row : table.rows) starts.push_back({row[0], row[1]});
  if (starts.empty()) throw InputError(path + ": no start points (need rows after the header x,y)");
  return starts;
}

struct Displacements {
  double mean = 0.0, max = 0.0;
};

Displacements displacements(const std::vector<PredictedPosition>& positions) {
  Displacements d;
  for (const auto& p : positions) {
    const double s = std::hypot(p.x - p.x0, p.y - p.y0);
    d.mean += s / static_cast<double>(positions.size());
    d.max = std::max(d.max, s);
  }
  return d;
}

void add_predict(CLI::App& group) {
  struct Options {
    PlateMode mode;
    bool allow_above_1 = false;
    PredictOptions predict;
    std::string method = "averaged", integrator = "gsl-rk8pd", region, init, out;
    int grid = -1;  // -1: not given
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("predict", "positions after a time of particles released at rest (Fig. 6.5)");
  add_mode_options(verb, o->mode, o->allow_above_1);
  verb->add_option("--t", o->predict.t_end, "time (s)")->required();
  auto* grid = verb->add_option("--grid", o->grid, "N x N start points at the cell centres of the region");
  auto* region = verb->add_option("--region", o->region, "upper-right (quarter (Lx/2, Lx) x (Ly/2, Ly)) or full");
  auto* init = verb->add_option("--init", o->init, "CSV of start points, header x,y");
  grid->needs(region);
  region->needs(grid);
  grid->excludes(init);
  verb->add_option("--method", o->method, "averaged (eq. 6.6) or full (un-averaged eq. 6.3-6.5)")->capture_default_str();
  verb->add_option("--integrator", o->integrator, "gsl-rk8pd or cvode-adams")->capture_default_str();
  verb->add_option("--rtol", o->predict.rtol, "integrator relative tolerance")->capture_default_str();
  verb->add_option("--threads", o->predict.threads, "worker threads (0: all); results do not depend on it");
  verb->add_option("--out", o->out, "CSV x0,y0,x,y (and FILE.png / FILE.svg)")->required();
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    validate_mode(o->mode, "");
    o->predict.method = parse_predict_method(o->method, "--method");
    o->predict.integrator = parse_trajectory_integrator(o->integrator, "--integrator");
    require_sub_g(o->mode, o->allow_above_1,
                  o->predict.method == PredictMethod::averaged ? "the averaged prediction (eq. 6.6)"
                                                               : "the small-slope contact model of eq. 6.3-6.5");
    if (o->grid == -1 && o->init.empty()) throw InputError("give start points: --grid N --region R, or --init FILE.csv");
    const std::vector<StartPoint> starts =
        o->init.empty() ? grid_start_points(o->mode, o->grid, parse_region(o->region)) : read_start_points(o->init);
    validate_start_points(o->mode, starts, o->init.empty() ? "--grid" : o->init);
    const auto start = std::chrono::steady_clock::now();
    const Prediction prediction = predict_positions(o->mode, starts, o->predict);
    const double wall = seconds_since(start);
    CsvText csv({"x0", "y0", "x", "y"});
    for (const auto& p : prediction.positions) {
      csv << p.x0 << p.y0 << p.x << p.y;
      csv.end_row();
    }
    write_file_atomically(o->out, csv.text());
    const Displacements moved = displacements(prediction.positions);
    nlohmann::json j{{"particles", starts.size()}, {"method", o->method}, {"integrator", o->integrator},
                     {"rtol", o->predict.rtol}, {"t", o->predict.t_end}, {"steps", prediction.steps},
                     {"rhs_evaluations", prediction.rhs_evaluations}, {"mean_displacement_m", moved.mean},
                     {"max_displacement_m", moved.max}, {"out", o->out}, {"mode", mode_json(o->mode)}};
    std::ostringstream text;
    text << "predicted " << starts.size() << " positions after " << o->predict.t_end << " s (" << o->method
         << "): mean displacement " << moved.mean << " m\n";
    if (o->predict.method == PredictMethod::full) {
      PredictOptions averaged = o->predict;
      averaged.method = PredictMethod::averaged;
      const Prediction reference = predict_positions(o->mode, starts, averaged);
      double sum2 = 0.0, largest = 0.0;
      for (std::size_t i = 0; i < starts.size(); ++i) {
        const double e = std::hypot(prediction.positions[i].x - reference.positions[i].x,
                                    prediction.positions[i].y - reference.positions[i].y);
        sum2 += e * e;
        largest = std::max(largest, e);
      }
      const double rms = std::sqrt(sum2 / static_cast<double>(starts.size()));
      j["difference_from_averaged"] = {{"rms_m", rms}, {"max_m", largest},
                                       {"rms_over_mean_displacement", moved.mean > 0.0 ? rms / moved.mean : 0.0}};
      text << "full vs averaged: rms difference " << rms << " m, largest " << largest << " m\n";
    }
    j["wall_time_s"] = wall;
    const auto [dir, name] = figure_target(o->out);
    const bool figure = render_figures("chladni_predict", dir, {{"name", name}, {"grid_n", std::to_string(std::max(o->grid, 0))}});
    j["figure"] = figure ? (dir / (name + ".png")).string() : "";
    report(o->json, j, text.str());
  });
}

void add_numbers(CLI::App& group) {
  struct Options {
    SetupParameters setup;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("numbers", "dimensionless numbers of a set-up: Gamma, B (eq. 5.3), response time, boundary layer");
  verb->add_option("--d", o->setup.d, "particle diameter (m)")->required();
  verb->add_option("--rho", o->setup.rho, "particle density (kg/m^3)")->required();
  verb->add_option("--a", o->setup.a, "vibration amplitude (m)")->required();
  verb->add_option("--f", o->setup.f, "frequency (Hz)")->required();
  verb->add_option("--mu-gas", o->setup.mu_gas, "gas dynamic viscosity (Pa s)")->capture_default_str();
  verb->add_option("--rho-gas", o->setup.rho_gas, "gas density (kg/m^3)")->capture_default_str();
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    const DimensionlessNumbers n = dimensionless_numbers(o->setup);
    nlohmann::json j{{"gamma", n.gamma}, {"B", n.B}, {"response_time_s", n.response_time_s},
                     {"response_time_over_period", n.response_time_over_period}, {"boundary_layer_m", n.boundary_layer_m},
                     {"amplitude_over_boundary_layer", n.amplitude_over_boundary_layer},
                     {"particle_reynolds", n.particle_reynolds}, {"history_parameter", n.history_parameter},
                     {"warnings", n.warnings},
                     {"inputs", {{"d", o->setup.d}, {"rho", o->setup.rho}, {"a", o->setup.a}, {"f", o->setup.f},
                                 {"mu_gas", o->setup.mu_gas}, {"rho_gas", o->setup.rho_gas}}}};
    std::ostringstream text;
    text << "Gamma = " << n.gamma << ", B = " << n.B << ", tau_p/T = " << n.response_time_over_period
         << ", delta = " << n.boundary_layer_m << " m\n";
    for (const auto& w : n.warnings) text << "warning: " << w << "\n";
    report(o->json, j, text.str());
  });
}

void add_plate_flow(CLI::App& group) {
  struct Options {
    PlateFlowSetup setup;
    double x = NAN, y = NAN, t = NAN;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("plate-flow", "height-averaged air flow over a flexible plate under a cover (eq. 2.32-2.34)");
  verb->add_option("--L", o->setup.L, "plate period length L of sin(2 pi x / L) (m)")->required();
  verb->add_option("--H", o->setup.H, "cover height (m)")->required();
  verb->add_option("--a", o->setup.a, "plate amplitude (m)")->required();
  verb->add_option("--f", o->setup.f, "frequency (Hz)")->required();
  verb->add_option("--x", o->x, "point (m)")->required();
  verb->add_option("--y", o->y, "point (m)")->required();
  verb->add_option("--t", o->t, "time (s)")->required();
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    const PlateFlow flow = plate_driven_flow(o->setup, o->x, o->y, o->t);
    nlohmann::json j{{"ux", flow.ux}, {"uy", flow.uy}, {"R", flow.R}, {"plate_velocity", flow.plate_velocity},
                     {"amplitude_over_gap", flow.amplitude_over_gap}, {"acoustic_number", flow.acoustic_number},
                     {"warnings", flow.warnings},
                     {"inputs", {{"L", o->setup.L}, {"H", o->setup.H}, {"a", o->setup.a}, {"f", o->setup.f}, {"x", o->x},
                                 {"y", o->y}, {"t", o->t}}}};
    std::ostringstream text;
    text << "u = (" << flow.ux << ", " << flow.uy << ") m/s, R = L/(4 pi H) = " << flow.R << "\n";
    for (const auto& w : flow.warnings) text << "warning: " << w << "\n";
    report(o->json, j, text.str());
  });
}

}  // namespace

void add_chladni_commands(CLI::App& app) {
  auto* group = app.add_subcommand("chladni", "Chladni theory: averaged acceleration field, predictions, dimensionless numbers");
  group->require_subcommand(1);
  add_field(*group);
  add_predict(*group);
  add_numbers(*group);
  add_plate_flow(*group);
  add_chladni_work_precision_command(*group);
}

}  // namespace nvs::cli
