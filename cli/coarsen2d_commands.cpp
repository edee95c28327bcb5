// `nvs coarsen2d ...`: the 2D cone model of thesis section 4.8 (SPEC.md section 5). Verb: cells (the
// additively weighted Voronoi cells of a set of cones and the integrals that drive eq. 4.8-4.9).
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "coarsen2d/cell_integrals.hpp"
#include "common/csv_table.hpp"

#include <chrono>
#include <memory>
#include <sstream>

namespace nvs::cli {

namespace {

using namespace nvs::coarsen2d;

struct ModelOptions {
  double L = 1.0, tan_alpha = default_tan_alpha, C = 1.0;
  std::string bc = "walls";
};

void add_model_options(CLI::App* verb, ModelOptions& o) {
  verb->add_option("--box", o.L, "side L of the box [0, L]^2")->capture_default_str();
  verb->add_option("--bc", o.bc, "walls (cells cut by the box) or periodic")->capture_default_str();
  verb->add_option("--tan-alpha", o.tan_alpha, "slope tan(alpha) of every cone (default tan 18.5 deg)");
  verb->add_option("--C", o.C, "mobility constant C of eq. 4.8-4.9")->capture_default_str();
}

ConeModel model_from(const ModelOptions& o) {
  ConeModel model{o.L, o.tan_alpha, o.C, parse_box_boundary(o.bc, "--bc")};
  validate_model(model, "");
  return model;
}

std::vector<Cone> read_cones(const std::string& path, const ConeModel& model) {
  const CsvTable table = read_numeric_csv(path, {"x", "y", "h"});
  std::vector<Cone> cones;
  for (const auto& row : table.rows) cones.push_back({row[0], row[1], row[2]});
  if (cones.empty()) throw InputError(path + ": no heaps (need at least one row after the header x,y,h)");
  validate_cones(cones, model, path, table.line_numbers);
  return cones;
}

void add_cells(CLI::App& group) {
  struct Options {
    ModelOptions model;
    std::string init;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("cells", "cells of the cone envelope and their integrals (area, volume, material, Ic, Is, I3)");
  verb->add_option("--init", o->init, "CSV with header x,y,h (apex and height), one row per heap")->required();
  add_model_options(verb, o->model);
  verb->add_flag("--json", o->json, "print the result as one JSON object");
  verb->callback([o] {
    const ConeModel model = model_from(o->model);
    const std::vector<Cone> cones = read_cones(o->init, model);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<CellIntegrals> cells = cone_cells(cones, model);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json heaps = nlohmann::json::array();
    std::ostringstream text;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const CellIntegrals& c = cells[i];
      const auto [vx, vy] = peak_velocity(c, model.C);
      heaps.push_back({{"id", i}, {"hidden", c.hidden}, {"area", c.area}, {"volume", c.volume}, {"material", c.material},
                       {"Ic", c.Ic}, {"Is", c.Is}, {"I3", c.I3}, {"vx", vx}, {"vy", vy}, {"neighbours", c.neighbours}});
      text << "heap " << i << (c.hidden ? " hidden" : "") << ": area " << c.area << ", material " << c.material
           << ", velocity (" << vx << ", " << vy << ")\n";
    }
    report(o->json, {{"heaps", heaps}, {"wall_time_s", wall}, {"box", model.L}, {"bc", to_string(model.bc)},
                     {"tan_alpha", model.tan_alpha}, {"C", model.C}},
           text.str());
  });
}

}  // namespace

void add_coarsen2d_commands(CLI::App& app) {
  auto* group = app.add_subcommand("coarsen2d", "2D cone coarsening model (thesis section 4.8): cells on CGAL's Apollonius graph");
  group->require_subcommand(1);
  add_cells(*group);
}

}  // namespace nvs::cli
