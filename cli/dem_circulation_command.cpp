// `nvs dem circulation RUN_DIR`: the Faraday circulation of a shaken bed from a run's particle
// snapshots (validation/faraday_circulation.hpp; thesis Fig. 3.2): the mean displacement per
// cycle of the interior towards the nearest heap peak and of the surface layer away from it on
// stdout (JSON with --json), and with --out the per-bin mean displacements as CSV with an arrow
// figure over the last cycle's surface. The box and the drive come from RUN_DIR/scene.toml, or
// from --scene.
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "cli/shaken_run.hpp"
#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/error.hpp"
#include "common/figures.hpp"
#include "validation/faraday_circulation.hpp"

#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

namespace nvs::cli {

namespace {

struct CirculationArgs {
  std::string run, scene, out;
  int cycles = 25;
  double bin = 2e-3, surface_depth = 1.5e-3, column_width = 1e-3, prominence = 2e-3;
  bool json = false;
};

void circulation_verb(const CirculationArgs& a) {
  const std::filesystem::path run(a.run);
  validation::CirculationOptions o;
  o.surface = shaken_run_drive(run, a.scene);
  o.surface.column_width = a.column_width;
  o.surface.criteria.prominence = a.prominence;
  o.cycles = a.cycles;
  o.bin = a.bin;
  o.surface_depth = a.surface_depth;
  const auto snapshots = dem::read_pvd(run / "particles.pvd");
  const validation::Circulation c = validation::faraday_circulation(snapshots, o);

  std::ostringstream text;
  text << c.cycles.size() << " cycle(s) from cycle " << c.cycles.front() << ": interior inward " << c.inward_interior
       << " m per cycle (" << c.interior_samples << " particle-cycles), surface outward " << c.outward_surface << " m per cycle ("
       << c.surface_samples << ")\n";
  if (!a.out.empty()) {
    const std::filesystem::path out(a.out);
    std::filesystem::create_directories(out);
    CsvText table({"x", "z", "dx", "dz", "samples"});
    for (const auto& b : c.bins) {
      table << b.x << b.z << b.dx << b.dz << static_cast<double>(b.samples);
      table.end_row();
    }
    write_file_atomically(out / "circulation.csv", table.text());
    // The surface the arrows are drawn under: the last pair's end.
    const auto picks = validation::pressed_snapshots(snapshots, o.surface.frequency, o.surface.phase);
    const dem::SnapshotParticles last = dem::read_vtp_snapshot(picks.back().snapshot->file);
    std::vector<double> x(last.position.size()), z(last.position.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = last.position[i].x;
      z[i] = last.position[i].z;
    }
    const auto top = validation::surface_heights(x.size(), x.data(), z.data(), last.radius.data(), o.surface.x_min, o.surface.x_max,
                                                 o.surface.column_width);
    CsvText profile({"x", "height"});
    for (std::size_t k = 0; k < top.size(); ++k) {
      profile << o.surface.x_min + (static_cast<double>(k) + 0.5) * o.surface.column_width << top[k];
      profile.end_row();
    }
    write_file_atomically(out / "circulation_surface.csv", profile.text());
    render_figures("circulation", out);
  }
  nlohmann::json cycles = nlohmann::json::array();
  for (long long k : c.cycles) cycles.push_back(k);
  report(a.json, {{"cycles", cycles}, {"inward_interior_m_per_cycle", number_or_null(c.inward_interior)},
                  {"outward_surface_m_per_cycle", number_or_null(c.outward_surface)}, {"interior_samples", c.interior_samples},
                  {"surface_samples", c.surface_samples}, {"bins", c.bins.size()}, {"bin_m", o.bin}, {"surface_depth_m", o.surface_depth}},
         text.str());
}

}  // namespace

void add_dem_circulation_command(CLI::App& dem) {
  auto a = std::make_shared<CirculationArgs>();
  auto* v = dem.add_subcommand("circulation", "a shaken bed's Faraday circulation from a run's snapshots: displacement per cycle");
  v->add_option("run", a->run, "the run's folder (its particles.pvd and snapshots)")->required();
  v->add_option("--scene", a->scene, "the run's scene (default RUN_DIR/scene.toml)");
  v->add_option("--out", a->out, "folder for circulation.csv, circulation_surface.csv and the arrow figure");
  v->add_option("--cycles", a->cycles, "average over the last this many cycles (thesis Fig. 3.2: 25)");
  v->add_option("--bin", a->bin, "size of the x-z bins the displacements are averaged in (m)");
  v->add_option("--surface-depth", a->surface_depth, "depth below the bed's top of the avalanching surface layer (m)");
  v->add_option("--column-width", a->column_width, "width of the surface's columns (m)");
  v->add_option("--prominence", a->prominence, "how far a heap must stand out (m)");
  v->add_flag("--json", a->json, "print one JSON object on stdout");
  v->callback([a] {
    if (a->cycles < 1) throw InputError("--cycles = " + std::to_string(a->cycles) + ": must be at least 1");
    require_positive(a->bin, "--bin");
    require_positive(a->surface_depth, "--surface-depth");
    require_positive(a->column_width, "--column-width");
    require_positive(a->prominence, "--prominence");
    circulation_verb(*a);
  });
}

}  // namespace nvs::cli
