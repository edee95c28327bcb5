// `nvs plate ...`: plate mechanics of thesis chapter 6 and appendix A (docs/design.md section 6).
// Verbs: deflection (self-weight bending anywhere on the plate, with its error bound), coefficient
// (the dimensionless centre deflection, 0.00406 / 0.0737 for the square), frequency (omega_kl, in
// vacuum or in air), ratio (R = d_bend / a_max), materials (the presets and their sources),
// work-precision (series error against cost).
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "cli/plate_options.hpp"
#include "common/elapsed.hpp"
#include "common/units.hpp"
#include "plate_mechanics/bending_ratio.hpp"
#include "plate_mechanics/deflection.hpp"
#include "plate_mechanics/materials.hpp"
#include "plate_mechanics/natural_frequency.hpp"

#include <chrono>
#include <memory>
#include <numbers>
#include <sstream>

namespace nvs::cli {

namespace {

using namespace nvs::plate;

constexpr double default_series_tol = 1e-12;

void require_converged(const SeriesDeflection& d, double tol, const std::string& what) {
  if (!d.converged) {
    throw SolverError(what + ": the " + d.method + " reached its work limit (" + std::to_string(d.terms) +
                      " terms) with error bound " + format_double(d.error_estimate) + " for |w| = " +
                      format_double(std::abs(d.w)) + ", above the requested --tol " + format_double(tol) +
                      " (points very close to a corner converge slowly)");
  }
}

nlohmann::json series_json(const SeriesDeflection& d) {
  return {{"error_estimate", d.error_estimate}, {"terms", d.terms}, {"method", d.method}, {"converged", d.converged}};
}

void add_deflection(CLI::App& group) {
  struct Options {
    PlateOptions plate;
    double x = NAN, y = NAN, tol = default_series_tol;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("deflection", "static deflection under the plate's own weight (Navier series)");
  add_plate_options(verb, o->plate, false);
  verb->add_option("--x", o->x, "point (m); default the centre a/2");
  verb->add_option("--y", o->y, "point (m); default the centre b/2");
  verb->add_option("--tol", o->tol, "relative tolerance on w")->capture_default_str();
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    const Plate p = plate_from_options(o->plate);
    const double x = std::isnan(o->x) ? 0.5 * p.a : o->x, y = std::isnan(o->y) ? 0.5 * p.b : o->y;
    const auto start = std::chrono::steady_clock::now();
    const SeriesDeflection d = self_weight_deflection(p, x, y, o->tol);
    const double wall = seconds_since(start);
    require_converged(d, o->tol, "deflection at (" + format_double(x) + ", " + format_double(y) + ")");
    nlohmann::json j = series_json(d);
    j["w"] = d.w;
    j["D"] = bending_stiffness(p);
    j["x"] = x;
    j["y"] = y;
    j["tol"] = o->tol;
    j["load_Pa"] = mass_per_area(p) * gravity_acceleration;
    j["plate"] = plate_json(p, o->plate);
    j["wall_time_s"] = wall;
    std::ostringstream text;
    text << "w(" << x << ", " << y << ") = " << format_double(d.w) << " m  (error bound " << d.error_estimate << ", "
         << d.terms << " terms, " << d.method << ")\n";
    report(o->json, j, text.str());
  });
}

void add_coefficient(CLI::App& group) {
  struct Options {
    std::string kind = "plate";
    double aspect = 1.0, tol = 1e-13;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("coefficient",
                                    "centre coefficient: w D/(p a^4) for a plate, w T/(p a^2) for a membrane");
  verb->add_option("--kind", o->kind, "plate or membrane")->capture_default_str();
  verb->add_option("--aspect", o->aspect, "b / a")->capture_default_str();
  verb->add_option("--tol", o->tol, "relative tolerance")->capture_default_str();
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    const PlateKind kind = parse_plate_kind(o->kind, "--kind");
    require_positive(o->tol, "--tol");
    const auto start = std::chrono::steady_clock::now();
    const SeriesDeflection d = centre_coefficient(kind, o->aspect, o->tol);
    require_converged(d, o->tol, "centre coefficient");
    nlohmann::json j = series_json(d);
    j["coefficient"] = d.w;
    j["kind"] = o->kind;
    j["aspect"] = o->aspect;
    j["tol"] = o->tol;
    j["wall_time_s"] = seconds_since(start);
    report(o->json, j, o->kind + " centre coefficient (b/a = " + format_double(o->aspect) + "): " + format_double(d.w) +
                           " +- " + format_double(d.error_estimate) + "\n");
  });
}

nlohmann::json air_json(const std::optional<AirLoading>& air) {
  if (!air) return nullptr;
  return {{"rho_air", air->rho_air}, {"bulk_modulus", air->bulk_modulus}, {"sides", air->sides},
          {"wavenumber", air->wavenumber == AirWavenumber::mode ? "mode" : "thesis"}};
}

void add_frequency(CLI::App& group) {
  struct Options {
    PlateOptions plate;
    int k = 0, l = 0;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("frequency", "natural frequency of the k x l mode (eq. 6.26; in air eq. 6.10)");
  verb->add_option("--k", o->k, "half-wavelengths along x")->required();
  verb->add_option("--l", o->l, "half-wavelengths along y")->required();
  add_plate_options(verb, o->plate, true);
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    const Plate p = plate_from_options(o->plate);
    const auto air = air_from_options(o->plate);
    const auto start = std::chrono::steady_clock::now();
    const double omega_vacuum = natural_angular_frequency(p, o->k, o->l);
    nlohmann::json j{{"k", o->k}, {"l", o->l}, {"omega_vacuum", omega_vacuum}, {"plate", plate_json(p, o->plate)},
                     {"air", air_json(air)}};
    double omega = omega_vacuum;
    if (air) {
      const AirFrequency in_air = natural_angular_frequency_in_air(p, o->k, o->l, *air);
      omega = in_air.omega;
      j["added_mass"] = in_air.added_mass;
      j["air_wavenumber"] = in_air.wavenumber;
      j["brent_iterations"] = in_air.iterations;
    }
    j["omega"] = omega;
    j["f"] = omega / (2.0 * std::numbers::pi);
    j["wall_time_s"] = seconds_since(start);
    report(o->json, j, "f_" + std::to_string(o->k) + std::to_string(o->l) + " = " +
                           format_double(omega / (2.0 * std::numbers::pi)) + " Hz" + (air ? " (in air)\n" : "\n"));
  });
}

void add_ratio(CLI::App& group) {
  struct Options {
    PlateOptions plate;
    int k = 0, l = 0;
    double tol = default_series_tol;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("ratio", "R = d_bend / a_max: self-weight bending over the largest sub-g amplitude");
  verb->add_option("--k", o->k, "half-wavelengths along x")->required();
  verb->add_option("--l", o->l, "half-wavelengths along y")->required();
  add_plate_options(verb, o->plate, true);
  verb->add_option("--tol", o->tol, "relative tolerance on d_bend")->capture_default_str();
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    const Plate p = plate_from_options(o->plate);
    const auto air = air_from_options(o->plate);
    require_positive(o->tol, "--tol");
    const auto start = std::chrono::steady_clock::now();
    const BendingRatio r = bending_ratio(p, o->k, o->l, air, o->tol);
    nlohmann::json j{{"R", r.R}, {"d_bend", r.d_bend}, {"d_bend_error", r.d_bend_error}, {"a_max", r.a_max},
                     {"omega", r.omega}, {"f", r.omega / (2.0 * std::numbers::pi)}, {"omega_vacuum", r.omega_vacuum},
                     {"added_mass", r.added_mass}, {"k", o->k}, {"l", o->l}, {"plate", plate_json(p, o->plate)},
                     {"air", air_json(air)}, {"wall_time_s", seconds_since(start)}};
    report(o->json, j, "R = " + format_double(r.R) + " (d_bend = " + format_double(r.d_bend) + " m, a_max = " +
                           format_double(r.a_max) + " m)" + (r.R < 1.0 ? "; R < 1: the sub-g pattern can win\n" : "\n"));
  });
}

void add_materials(CLI::App& group) {
  auto json = std::make_shared<bool>(false);
  auto* verb = group.add_subcommand("materials", "list the material presets with the source of each value");
  verb->add_flag("--json", *json, "print the presets as one JSON object");
  verb->callback([json] {
    nlohmann::json list = nlohmann::json::array();
    std::ostringstream text;
    for (const auto& m : material_presets()) {
      list.push_back({{"name", m.name}, {"E", m.E}, {"nu", m.nu}, {"rho", m.rho}, {"source", m.source}});
      text << m.name << ": E = " << m.E << " Pa, nu = " << m.nu << ", rho = " << m.rho << " kg/m^3 (" << m.source << ")\n";
    }
    report(*json, {{"materials", list}}, text.str());
  });
}

}  // namespace

void add_plate_commands(CLI::App& app) {
  auto* group = app.add_subcommand("plate", "plate mechanics: Navier deflection, natural frequencies, ratio R");
  group->require_subcommand(1);
  add_deflection(*group);
  add_coefficient(*group);
  add_frequency(*group);
  add_ratio(*group);
  add_materials(*group);
  add_plate_work_precision_command(*group);
}

}  // namespace nvs::cli
