// One-way coupling (dem_reference/coupling/gas_cycle.hpp, thesis section 5.2): the particle-free
// gas of a shaken box recorded until it repeats, against hydrostatics in the accelerated frame;
// a bead settling in a replayed still gas against its drag law; and in the engine, the gas left
// exactly as the particle-free recording whatever the particles do, with restart and threads bit
// for bit, and the scene's one-way errors.
#include "air_box_scene.hpp"
#include "cli_sandbox.hpp"

#include "common/error.hpp"
#include "dem_reference/boundary_motion.hpp"
#include "dem_reference/scene.hpp"
#include "dem_reference/coupling/gas_coupling.hpp"
#include "dem_reference/coupling/gas_cycle.hpp"
#include "dem_reference/scene_file.hpp"
#include "validation/gas_validation.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

using namespace nvs::test;
namespace gas = nvs::dem::gas;
namespace coupling = nvs::dem::coupling;
using Catch::Matchers::Contains;

TEST_CASE("gas one-way: a shaken box's particle-free gas repeats, and its replay is hydrostatic in the box's frame", "[gas][one-way]") {
  // Thesis section 2.6.4's box, 5 x 5 x 50 mm at 25 Hz and a = 10 mm, on a column of 10 cells.
  gas::GridShape grid;
  grid.cells = {1, 1, 10};
  grid.spacing = {5e-3, 5e-3, 5e-3};
  gas::GasSolver solver(grid, gas::Boundaries{}, gas::GasProperties{});
  nvs::dem::SinusoidalMotion box{{0.0, 0.0, 0.01}, 2.0 * std::numbers::pi * 25.0, 0.0};
  const nvs::dem::Vec3 gravity{0.0, 0.0, -9.81};
  coupling::GasCycleSettings s;
  s.period = 0.04;
  s.gas_time_step = 0.04 / 40;
  s.body_acceleration = [&](double t) { return gravity - box.acceleration(t); };
  const coupling::GasCycle cycle(solver, s);
  CHECK(cycle.levels() == 40);
  CHECK(cycle.cycles() >= 2);
  CHECK(cycle.cycles() < s.max_cycles);
  CHECK(cycle.change() <= s.tolerance);
  const gas::GasProperties air;
  for (int level : {3, 10, 25}) {
    const double t = level * s.gas_time_step;
    cycle.load(t, solver);
    const gas::Field p = solver.fields().pressure;
    // The same level a whole number of cycles later, and before the recording began.
    cycle.load(t + 7 * s.period, solver);
    CHECK(solver.fields().pressure.values() == p.values());
    cycle.load(t - 3 * s.period, solver);
    CHECK(solver.fields().pressure.values() == p.values());
    // dp/dz = rho_g (g - a_box)_z in the middle of the column (the box-frame validation's check).
    const double g_z = s.body_acceleration(t).z;
    const double rho = air.density(air.pressure + p(0, 0, 5));
    const double gradient = (p(0, 0, 5) - p(0, 0, 4)) / grid.spacing.z;
    CHECK(gradient == Approx(rho * g_z).epsilon(1e-3));
  }
  gas::GasSolver other(grid, gas::Boundaries{}, gas::GasProperties{});
  coupling::GasCycleSettings uneven = s;
  uneven.period = 0.0405;
  CHECK_THROWS_WITH(coupling::GasCycle(other, uneven), Contains("not a whole number of gas steps"));
  coupling::GasCycleSettings hurried = s;
  hurried.max_cycles = 2;
  hurried.tolerance = 1e-300;
  CHECK_THROWS_WITH(coupling::GasCycle(other, hurried), Contains("did not repeat within 2 cycles"));
}

TEST_CASE("gas one-way: a bead settling in a replayed still gas reaches its drag law's terminal velocity", "[gas][one-way][validation]") {
  nvs::validation::SettlingOptions o;
  o.t_end = 0.12;
  o.coupling = "one-way";
  const auto cases = nvs::validation::validate_settling(o, {"stokes"});
  REQUIRE(cases.size() == 1);
  CHECK(cases[0].rel_error < 0.01);
}

namespace {

// The shared air box, shaken in its own frame at Gamma = 1 (250 Hz, a = 4 um), its air one-way coupled.
std::string one_way_box(const std::string& gas_extra) {
  return air_box_scene("amplitude = [0.0, 0.0, 4e-6]\nfrequency = 250.0\nframe = \"box\"", "coupling = \"one-way\"\n" + gas_extra);
}

}  // namespace

TEST_CASE("gas one-way in the engine: the gas is the particle-free recording, restart and threads bit for bit", "[gas][one-way][cli]") {
  Sandbox box;
  const auto scene_file = box.write("oneway.toml", one_way_box(""));
  const auto scene = nvs::dem::load_scene(scene_file);
  auto sim = nvs::dem::build_simulation(scene, 1);
  auto* coupled = dynamic_cast<coupling::GasCoupling*>(sim->force_field());
  REQUIRE(coupled != nullptr);
  REQUIRE(coupled->settings().one_way.has_value());
  const long long steps = std::llround(scene.t_end / *scene.time_step);
  sim->advance(steps);
  // The same cycle recorded on a gas of its own: the particles changed nothing in it.
  gas::GasSolver alone(coupled->gas().grid(), coupled->gas().boundaries(), coupled->gas().gas());
  const coupling::GasCycle cycle(alone, *coupled->settings().one_way);
  cycle.load(sim->state().time, alone);
  for (int c = 0; c < 3; ++c) CHECK(alone.fields().velocity[c].values() == coupled->gas().fields().velocity[c].values());
  CHECK(alone.fields().pressure.values() == coupled->gas().fields().pressure.values());
  // The gas did move: the box's shaking pumps it about the beads.
  double speed = 0.0;
  for (double u : alone.fields().velocity[2].values()) speed = std::max(speed, std::abs(u));
  CHECK(speed > 0.0);

  const auto full = box.nvs("dem run " + quoted(scene_file) + " --out " + quoted(box.dir / "full") + " --json");
  INFO(full.err);
  REQUIRE(full.status == 0);
  const auto j = nlohmann::json::parse(full.out);
  CHECK(j["gas"]["coupling"] == "one-way");
  CHECK(read_text(box.dir / "full" / "scene.toml") == read_text(scene_file));  // the run's own copy of its scene
  CHECK(j["gas"]["one_way_cycles"].get<int>() >= 2);
  CHECK(j["gas"]["one_way_change"].get<double>() <= 1e-3);
  CHECK(j["energy_end"]["gas_work"].get<double>() != 0.0);
  REQUIRE(box.nvs("dem run " + quoted(scene_file) + " --out " + quoted(box.dir / "half") + " --t-end 0.002").status == 0);
  const auto rest = box.nvs("dem run " + quoted(scene_file) + " --out " + quoted(box.dir / "rest") + " --restart " +
                            quoted(box.dir / "half" / "checkpoint.bin"));
  INFO(rest.err);
  REQUIRE(rest.status == 0);
  CHECK(read_text(box.dir / "rest" / "checkpoint.bin") == read_text(box.dir / "full" / "checkpoint.bin"));
  REQUIRE(box.nvs("dem run " + quoted(scene_file) + " --out " + quoted(box.dir / "two") + " --threads 2").status == 0);
  CHECK(read_text(box.dir / "two" / "checkpoint.bin") == read_text(box.dir / "full" / "checkpoint.bin"));
}

TEST_CASE("gas one-way in the engine: a period that is no whole number of gas steps, or none at all, exits 2", "[gas][one-way][cli][input]") {
  Sandbox box;
  const auto uneven = box.nvs("dem run " + quoted(box.write("uneven.toml", one_way_box("one_way_period = 3.03e-3"))) + " --out " +
                              quoted(box.dir / "u"));
  CHECK(uneven.status == 2);
  CHECK_THAT(uneven.err, Contains("uneven.toml") && Contains("not a whole number of gas steps"));
  std::string still = one_way_box("");
  still.replace(still.find("amplitude = [0.0, 0.0, 4e-6]"), 28, "amplitude = [0.0, 0.0, 0.0]");
  const auto none = box.nvs("dem run " + quoted(box.write("still.toml", still)) + " --out " + quoted(box.dir / "s"));
  CHECK(none.status == 2);
  CHECK_THAT(none.err, Contains("one_way_period"));
}
