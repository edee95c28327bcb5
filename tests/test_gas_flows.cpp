// The gas phase and its coupling on textbook flows (validation/gas_validation.hpp, small versions of
// `nvs validate packed-bed | settling | gas-conservation | box-frame | channel`), each against an
// independent value: Ergun's equation, a drag law's terminal velocity, conservation of mass and
// momentum, hydrostatics in an accelerated frame, Poiseuille's parabola. Then the engine with gas:
// restart and thread count bit for bit, and the errors a bad gas gives.
#include "air_box_scene.hpp"
#include "cli_sandbox.hpp"
#include "dem_reference/coupling/drag_closures.hpp"
#include "dem_reference/gas/gas_solver.hpp"
#include "common/error.hpp"
#include "validation/gas_validation.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

using namespace nvs::test;
namespace gas = nvs::dem::gas;

TEST_CASE("gas: a fixed bed's pressure drop follows Ergun's equation", "[gas][validation]") {
  nvs::validation::PackedBedOptions o;
  o.velocities = {0.05, 0.4};
  o.layers = 8;
  const auto r = nvs::validation::validate_packed_bed(o);
  CHECK(r.porosity == Approx(1.0 - M_PI / 6.0).epsilon(1e-12));  // simple cubic packing
  REQUIRE(r.rel_error.size() == 2);
  CHECK(r.max_rel_error < 1e-3);
  // The inertial term matters at the higher velocity: the drop is not linear in U.
  CHECK(r.pressure_drop_per_length[1] / r.pressure_drop_per_length[0] > 1.1 * 8.0);
}

TEST_CASE("gas: a fluidised bed's pressure drop levels off at its weight", "[gas][validation]") {
  nvs::validation::FluidisationOptions o;
  o.particles = 600;
  o.width = 4e-3;
  o.height = 12e-3;
  o.levels = 8;
  o.level_time = 0.03;
  const auto r = nvs::validation::validate_fluidisation(o);
  // A fluidised bed's weight is carried by the gas (less what the walls hold by friction); a fixed
  // bed's drop grows with the inflow.
  CHECK(r.plateau_over_bed_weight > 0.85);
  CHECK(r.plateau_over_bed_weight < 1.05);
  CHECK(r.pressure_drop[1] > 1.8 * r.pressure_drop[0]);
  CHECK(r.pressure_drop[0] < 0.3 * r.bed_weight_per_area);
  // The break lies near Ergun's u_mf at the settled bed's porosity (a narrow column's walls
  // loosen the bed beside them, so the bed lets the gas through more easily than Ergun's).
  CHECK(r.u_mf > 0.8 * r.u_mf_ergun);
  CHECK(r.u_mf < 2.0 * r.u_mf_ergun);
}

TEST_CASE("gas: a bead settling in still air reaches its drag law's terminal velocity", "[gas][validation]") {
  nvs::validation::SettlingOptions o;
  const auto cases = nvs::validation::validate_settling(o, {"stokes", "schiller-naumann"});
  REQUIRE(cases.size() == 2);
  for (const auto& c : cases) {
    INFO(c.closure << ": " << c.terminal_velocity << " against " << c.expected);
    CHECK(c.rel_error < 0.01);
  }
  // At Re ~ 0.6 the two laws differ by ~10 %: the test tells them apart.
  CHECK(cases[1].expected < 0.95 * cases[0].expected);
}

TEST_CASE("gas: mass in a closed box and momentum of gas and beads are conserved", "[gas][validation]") {
  nvs::validation::ConservationOptions o;
  o.gas_steps = 1000;
  const auto r = nvs::validation::validate_gas_conservation(o);
  CHECK(r.gas_mass_rel_drift < 1e-12);
  CHECK(r.momentum_rel_drift < 1e-12);
  CHECK(r.momentum_exchanged > 1e-3);  // the beads gave the gas a share of their momentum
}

TEST_CASE("gas: the shaken box in its own frame is hydrostatic in g - a_box", "[gas][validation]") {
  nvs::validation::BoxFrameOptions o;
  o.periods = 2;
  const auto r = nvs::validation::validate_box_frame(o);
  CHECK(r.max_pressure_gradient_rel_error < 1e-3);
  // The gas moves only by the column's compressible redistribution, a omega^3 H^2 / (8 c^2).
  CHECK(r.max_gas_speed > 0.8 * r.estimated_speed);
  CHECK(r.max_gas_speed < 1.5 * r.estimated_speed);
}

TEST_CASE("gas: channel flow develops Poiseuille's profile, to second order in the cell size", "[gas][validation]") {
  nvs::validation::ChannelOptions o;
  o.length = 0.02;
  o.height = 2e-3;
  o.nx = 40;
  o.nz = 8;
  o.time_step = 5e-4;
  o.steps = 600;
  const auto coarse = nvs::validation::validate_channel(o);
  o.nz = 16;
  o.nx = 80;
  o.time_step = 1.25e-4;
  o.steps = 2400;
  const auto fine = nvs::validation::validate_channel(o);
  INFO("errors " << coarse.profile_rel_error << " and " << fine.profile_rel_error);
  CHECK(coarse.developed_fraction > 4.0);
  CHECK(coarse.profile_rel_error < 0.03);
  CHECK(fine.profile_rel_error < coarse.profile_rel_error / 3.0);
}

TEST_CASE("gas: the Beetstra closure as printed (eq. 2.10) is eps times Beetstra et al.'s F in the solid fraction", "[gas]") {
  // Beetstra, van der Hoef & Kuipers (AIChE J. 53, 489, 2007), monodisperse: the drag normalised by
  // the Stokes drag on the superficial slip velocity, in the solid fraction phi and the superficial
  // Reynolds number; written here from the paper's form, independently of eq. 2.10's.
  auto paper = [](double phi, double re) {
    const double low = 10.0 * phi / ((1.0 - phi) * (1.0 - phi)) + (1.0 - phi) * (1.0 - phi) * (1.0 + 1.5 * std::sqrt(phi));
    const double high = 0.413 * re / (24.0 * (1.0 - phi) * (1.0 - phi)) *
                        (1.0 / (1.0 - phi) + 3.0 * phi * (1.0 - phi) + 8.4 * std::pow(re, -0.343)) /
                        (1.0 + std::pow(10.0, 3.0 * phi) * std::pow(re, -(1.0 + 4.0 * phi) / 2.0));
    return low + high;
  };
  using nvs::dem::coupling::DragClosure;
  for (const double phi : {0.05, 0.2, 0.4, 0.6})
    for (const double re : {0.01, 1.0, 30.0, 500.0}) {
      INFO("phi " << phi << ", Re " << re);
      CHECK(nvs::dem::coupling::drag_factor(DragClosure::beetstra, re, 1.0 - phi) == Approx((1.0 - phi) * paper(phi, re)).epsilon(1e-12));
    }
}

TEST_CASE("gas: the pressure correction through a Cholesky factor and through ICCG give the same flow", "[gas]") {
  // A channel 6 x 1 x 8 cells, periodic along x, driven by a body force along it, with a porous
  // slab of drag in its lower half: 30 steps with each linear solver.
  gas::GridShape grid;
  grid.cells = {6, 1, 8};
  grid.spacing = {1e-3, 1e-3, 1e-3};
  gas::Boundaries sides;
  sides[0].kind = sides[1].kind = gas::SideKind::periodic;
  sides[2].kind = sides[3].kind = gas::SideKind::free_slip;
  auto run = [&](gas::LinearSolver solver) {
    gas::PressureSolveSettings settings;
    settings.linear_solver = solver;
    gas::GasSolver g(grid, sides, gas::GasProperties{}, settings);
    CHECK(g.linear_solver() == solver);
    for (int c = 0; c < 3; ++c) {
      auto& eps = g.fields().face_porosity[c];
      auto& beta = g.fields().drag_coefficient[c];
      for (int k = 0; k < 4; ++k)
        for (int i = 0; i < eps.points()[0]; ++i) {
          eps(i, 0, k) = 0.6;
          beta(i, 0, k) = 2e3;
        }
    }
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 6; ++i) g.fields().porosity(i, 0, k) = g.fields().porosity_old(i, 0, k) = 0.6;
    g.fields().face_porosity_old = g.fields().face_porosity;
    for (int n = 1; n <= 30; ++n) g.step(1e-4, {2.0, 0.0, -9.81}, n * 1e-4);
    return g.fields();
  };
  const gas::GasFields cholesky = run(gas::LinearSolver::cholesky), iccg = run(gas::LinearSolver::iccg);
  double largest = 0.0, difference = 0.0;
  for (std::size_t v = 0; v < cholesky.velocity[0].values().size(); ++v) {
    largest = std::max(largest, std::abs(cholesky.velocity[0].values()[v]));
    difference = std::max(difference, std::abs(cholesky.velocity[0].values()[v] - iccg.velocity[0].values()[v]));
  }
  CHECK(largest > 1e-3);
  CHECK(difference < 1e-9 * largest);
  // The pressure's variations; its mean in a closed box is held by the mass alone, to the Newton
  // tolerance times p0 (1e-8 Pa).
  auto mean = [](const gas::Field& p) {
    double sum = 0.0;
    for (int k = 0; k < 8; ++k)
      for (int i = 0; i < 6; ++i) sum += p(i, 0, k);
    return sum / 48.0;
  };
  const double mean_cholesky = mean(cholesky.pressure), mean_iccg = mean(iccg.pressure);
  CHECK(std::abs(mean_cholesky - mean_iccg) < 1e-7);
  double p_largest = 0.0, p_difference = 0.0;
  for (int k = 0; k < 8; ++k)
    for (int i = 0; i < 6; ++i) {
      const double a = cholesky.pressure(i, 0, k) - mean_cholesky, b = iccg.pressure(i, 0, k) - mean_iccg;
      p_largest = std::max(p_largest, std::abs(a));
      p_difference = std::max(p_difference, std::abs(a - b));
    }
  CHECK(p_largest > 0.0);
  CHECK(p_difference < 1e-9 * p_largest);
  // What `automatic` stands for: Cholesky on a grid one cell thick or narrow, ICCG on a wide 3D one.
  auto chosen = [](int nx, int ny, int nz) {
    gas::GridShape s;
    s.cells = {nx, ny, nz};
    return gas::chosen_linear_solver(s, gas::LinearSolver::automatic);
  };
  CHECK(chosen(80, 1, 60) == gas::LinearSolver::cholesky);
  CHECK(chosen(400, 400, 1) == gas::LinearSolver::cholesky);
  CHECK(chosen(5, 5, 20) == gas::LinearSolver::cholesky);
  CHECK(chosen(8, 100, 8) == gas::LinearSolver::cholesky);
  CHECK(chosen(10, 10, 40) == gas::LinearSolver::iccg);
  CHECK(chosen(60, 60, 110) == gas::LinearSolver::iccg);
}

TEST_CASE("gas: an explicit step beyond its stability limit is a solver error that says so", "[gas]") {
  gas::GridShape grid;
  grid.cells = {2, 2, 4};
  grid.spacing = {1e-5, 1e-5, 1e-5};
  gas::GasSolver solver(grid, gas::Boundaries{}, gas::GasProperties{});
  CHECK_THROWS_WITH(solver.step(1e-4, {}), Catch::Matchers::Contains("viscous number"));
  CHECK_THROWS_AS(nvs::dem::coupling::drag_closure_named("stoke"), nvs::InputError);
}


TEST_CASE("gas in the engine: restart and 1 or 2 threads bit for bit, gas snapshots, energy balance", "[gas][cli]") {
  Sandbox box;
  const auto scene = box.write("air.toml", air_box_scene("", ""));
  const auto full = box.nvs("dem run " + quoted(scene) + " --out " + quoted(box.dir / "full") + " --json");
  INFO(full.err);
  REQUIRE(full.status == 0);
  const auto j = nlohmann::json::parse(full.out);
  REQUIRE(j.contains("gas"));
  CHECK(j["gas"]["steps"] == 200);
  CHECK(fs::exists(box.dir / "full" / "gas.pvd"));
  // The air slows the falling beads: the gas does negative work on them.
  CHECK(j["energy_end"]["gas_work"].get<double>() < 0.0);
  REQUIRE(box.nvs("dem run " + quoted(scene) + " --out " + quoted(box.dir / "half") + " --t-end 0.002").status == 0);
  const auto rest = box.nvs("dem run " + quoted(scene) + " --out " + quoted(box.dir / "rest") + " --restart " +
                            quoted(box.dir / "half" / "checkpoint.bin"));
  INFO(rest.err);
  REQUIRE(rest.status == 0);
  CHECK(read_text(box.dir / "rest" / "checkpoint.bin") == read_text(box.dir / "full" / "checkpoint.bin"));
  REQUIRE(box.nvs("dem run " + quoted(scene) + " --out " + quoted(box.dir / "two") + " --threads 2").status == 0);
  CHECK(read_text(box.dir / "two" / "checkpoint.bin") == read_text(box.dir / "full" / "checkpoint.bin"));
}

TEST_CASE("gas in the engine: bad gas steps exit 2, a failed pressure solve exits 3 keeping the checkpoint", "[gas][cli][input]") {
  Sandbox box;
  std::string text = air_box_scene("", "");
  text.replace(text.find("steps_per_gas_step = 10"), 23, "time_step = 2.5e-5");
  const auto off = box.nvs("dem run " + quoted(box.write("off.toml", text)) + " --out " + quoted(box.dir / "off"));
  CHECK(off.status == 2);
  CHECK_THAT(off.err, Catch::Matchers::Contains("gas.time_step") && Catch::Matchers::Contains("whole multiple"));
  const auto plate = box.nvs("dem run " + quoted(box.write("plate.toml", air_box_scene("", "") + "[plate]\nLx = 4e-3\nLy = 4e-3\n")) + " --out " + quoted(box.dir / "p"));
  CHECK(plate.status == 2);
  CHECK_THAT(plate.err, Catch::Matchers::Contains("[plate]") && Catch::Matchers::Contains("immersed boundaries"));
  // A run to its first checkpoint, then a restart that cannot meet its Newton tolerance.
  REQUIRE(box.nvs("dem run " + quoted(box.write("good.toml", air_box_scene("", ""))) + " --out " + quoted(box.dir / "run") + " --t-end 0.002").status == 0);
  const std::string kept = read_text(box.dir / "run" / "checkpoint.bin");
  const auto failed = box.nvs("dem run " + quoted(box.write("strict.toml", air_box_scene("", "newton_tolerance = 1e-300"))) + " --out " +
                              quoted(box.dir / "run") + " --restart " + quoted(box.dir / "run" / "checkpoint.bin"));
  CHECK(failed.status == 3);
  CHECK_THAT(failed.err, Catch::Matchers::Contains("gas step 1") && Catch::Matchers::Contains("did not converge") &&
                             Catch::Matchers::Contains("relative mass deficit"));
  CHECK(read_text(box.dir / "run" / "checkpoint.bin") == kept);
}
