// The [gas] table of a DEM scene (dem_reference/scene_file.cpp, docs/gas_scene_table.md): a full
// table and the defaults read into Scene::gas, the grid from `cells` or from a `cell_size` that
// divides the box, the six sides, and every bad input an InputError naming the key and the value.
#include "cli_sandbox.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"
#include "dem_reference/scene.hpp"
#include "dem_reference/scene_file.hpp"

#include <string>

using namespace nvs::test;
using nvs::dem::GasSpec;
using nvs::dem::load_scene;
using Catch::Matchers::Contains;

namespace {

// One particle in a 6 x 4 x 12 mm box; the tests append a [gas] table. 7 lines, so a [gas] table
// appended here starts on line 8.
const std::string box_scene = R"(t_end = 0.01
[[particle]]
position = [3e-3, 2e-3, 3e-3]
diameter = 1e-3
[box]
lower = [0.0, 0.0, 0.0]
upper = [6e-3, 4e-3, 12e-3]
)";

nvs::dem::Scene load_text(const std::string& text) {
  Sandbox box;
  return load_scene(box.write("scene.toml", text));
}

// The message of the InputError that loading `text` throws; fails the test if none is thrown.
std::string input_error(const std::string& text) {
  Sandbox box;
  const auto file = box.write("scene.toml", text);
  try {
    load_scene(file);
  } catch (const nvs::InputError& e) {
    const std::string message = e.what();
    // Every message starts with the scene file it came from.
    CHECK_THAT(message, Contains(file.string() + ":"));
    return message;
  }
  FAIL("no InputError for the scene:\n" << text);
  return {};
}

}  // namespace

TEST_CASE("gas scene: a scene without [gas] has no gas", "[gas][scene]") {
  const auto scene = load_text(box_scene);
  CHECK_FALSE(scene.gas.has_value());
}

TEST_CASE("gas scene: a full [gas] table", "[gas][scene]") {
  const auto scene = load_text(box_scene + R"([gas]
cells = [12, 8, 24]
viscosity = 1.0e-3
molar_mass = 0.004
temperature = 350.0
pressure = 2.0e5
closure = "ergun-wen-yu"
coupling = "one-way"
one_way_period = 0.02
steps_per_gas_step = 20
newton_tolerance = 1e-12
cg_tolerance = 1e-8
[gas.sides]
x_low = { kind = "periodic" }
x_high = { kind = "periodic" }
y_low = { kind = "free-slip" }
z_low = { kind = "inflow", velocity = [0.0, 0.1, 0.5] }
z_high = { kind = "pressure", pressure = 1.5e5 }
)");
  REQUIRE(scene.gas.has_value());
  const GasSpec& g = *scene.gas;
  CHECK(g.cells == std::array<int, 3>{12, 8, 24});
  CHECK(g.viscosity == 1.0e-3);
  CHECK(g.molar_mass == 0.004);
  CHECK(g.temperature == 350.0);
  CHECK(g.pressure == 2.0e5);
  CHECK(g.closure == "ergun-wen-yu");
  CHECK(g.coupling == "one-way");
  CHECK(g.one_way_period == 0.02);
  CHECK_FALSE(g.time_step.has_value());
  REQUIRE(g.steps_per_gas_step.has_value());
  CHECK(*g.steps_per_gas_step == 20);
  CHECK(g.newton_tolerance == 1e-12);
  CHECK(g.cg_tolerance == 1e-8);
  // x_low, x_high, y_low, y_high, z_low, z_high in that order.
  CHECK(g.sides[0].kind == "periodic");
  CHECK(g.sides[1].kind == "periodic");
  CHECK(g.sides[2].kind == "free-slip");
  CHECK(g.sides[3].kind == "no-slip");
  CHECK(g.sides[4].kind == "inflow");
  CHECK(g.sides[4].velocity.x == 0.0);
  CHECK(g.sides[4].velocity.y == 0.1);
  CHECK(g.sides[4].velocity.z == 0.5);
  CHECK_FALSE(g.sides[4].pressure.has_value());
  CHECK(g.sides[5].kind == "pressure");
  REQUIRE(g.sides[5].pressure.has_value());
  CHECK(*g.sides[5].pressure == 1.5e5);
  for (int k = 0; k < 4; ++k) {
    INFO("side " << k);
    CHECK_FALSE(g.sides[static_cast<std::size_t>(k)].pressure.has_value());
  }
}

TEST_CASE("gas scene: defaults of a [gas] table with only its grid", "[gas][scene]") {
  const auto scene = load_text(box_scene + "[gas]\ncells = [3, 2, 6]\n");
  REQUIRE(scene.gas.has_value());
  const GasSpec& g = *scene.gas;
  const GasSpec defaults;
  CHECK(g.cells == std::array<int, 3>{3, 2, 6});
  CHECK(g.viscosity == 1.8e-5);
  CHECK(g.molar_mass == 0.029);
  CHECK(g.temperature == 293.0);
  CHECK(g.pressure == 101325.0);
  CHECK(g.closure == "beetstra");
  CHECK(g.coupling == "two-way");
  CHECK(g.one_way_period == defaults.one_way_period);
  CHECK_FALSE(g.time_step.has_value());
  CHECK_FALSE(g.steps_per_gas_step.has_value());
  CHECK(g.newton_tolerance == defaults.newton_tolerance);
  CHECK(g.cg_tolerance == defaults.cg_tolerance);
  for (const auto& side : g.sides) {
    CHECK(side.kind == "no-slip");
    CHECK(side.velocity.x == 0.0);
    CHECK(side.velocity.y == 0.0);
    CHECK(side.velocity.z == 0.0);
    CHECK_FALSE(side.pressure.has_value());
  }
}

TEST_CASE("gas scene: cells from a cell_size that divides the box", "[gas][scene]") {
  SECTION("exact ratios") {
    const auto scene = load_text(box_scene + "[gas]\ncell_size = [0.5e-3, 0.5e-3, 1e-3]\ntime_step = 1e-4\n");
    REQUIRE(scene.gas.has_value());
    CHECK(scene.gas->cells == std::array<int, 3>{12, 8, 12});
    REQUIRE(scene.gas->time_step.has_value());
    CHECK(*scene.gas->time_step == 1e-4);
    CHECK_FALSE(scene.gas->steps_per_gas_step.has_value());
  }
  SECTION("ratios off a whole number by rounding only (6e-3 / 0.3e-3 = 20.000000000000004)") {
    const auto scene = load_text(box_scene + "[gas]\ncell_size = [0.3e-3, 0.1e-3, 0.3e-3]\n");
    REQUIRE(scene.gas.has_value());
    CHECK(scene.gas->cells == std::array<int, 3>{20, 40, 40});
  }
  SECTION("one cell per axis") {
    const auto scene = load_text(box_scene + "[gas]\ncell_size = [6e-3, 4e-3, 12e-3]\n");
    REQUIRE(scene.gas.has_value());
    CHECK(scene.gas->cells == std::array<int, 3>{1, 1, 1});
  }
}

TEST_CASE("gas scene: bad values in [gas] are input errors naming the key and the value", "[gas][scene]") {
  SECTION("an unknown key, with the line it is on") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\ncolour = \"blue\"\n");
    CHECK_THAT(m, Contains("scene.toml:10: key 'gas.colour': unknown key"));
  }
  SECTION("an unknown closure lists the allowed ones") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\nclosure = \"darcy\"\n");
    CHECK_THAT(m, Contains("key 'gas.closure'"));
    CHECK_THAT(m, Contains("'darcy': must be one of beetstra, ergun-wen-yu, schiller-naumann, stokes"));
  }
  SECTION("an unknown coupling") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\ncoupling = \"three-way\"\n");
    CHECK_THAT(m, Contains("key 'gas.coupling'"));
    CHECK_THAT(m, Contains("'three-way': must be one of one-way, two-way"));
  }
  SECTION("zero viscosity") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\nviscosity = 0.0\n");
    CHECK_THAT(m, Contains("key 'gas.viscosity': 0: must be positive"));
  }
  SECTION("negative pressure") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\npressure = -100.0\n");
    CHECK_THAT(m, Contains("key 'gas.pressure': -100: must be positive"));
  }
  SECTION("zero temperature") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\ntemperature = 0\n");
    CHECK_THAT(m, Contains("key 'gas.temperature': 0: must be positive"));
  }
  SECTION("negative molar mass") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\nmolar_mass = -0.029\n");
    CHECK_THAT(m, Contains("key 'gas.molar_mass': -0.029: must be positive"));
  }
  SECTION("a zero tolerance") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\ncg_tolerance = 0.0\n");
    CHECK_THAT(m, Contains("key 'gas.cg_tolerance': 0: must be positive"));
  }
  SECTION("both time_step and steps_per_gas_step") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\ntime_step = 1e-4\nsteps_per_gas_step = 10\n");
    CHECK_THAT(m, Contains("key 'gas.steps_per_gas_step'"));
    CHECK_THAT(m, Contains("either 'time_step' or 'steps_per_gas_step', not both"));
  }
  SECTION("steps_per_gas_step below 1") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\nsteps_per_gas_step = 0\n");
    CHECK_THAT(m, Contains("key 'gas.steps_per_gas_step': 0: must be at least 1"));
  }
  SECTION("one_way_period with two-way coupling") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\none_way_period = 0.02\n");
    CHECK_THAT(m, Contains("key 'gas.one_way_period'"));
    CHECK_THAT(m, Contains("only one-way coupling takes this key"));
  }
  SECTION("an unknown linear solver") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\nlinear_solver = \"lu\"\n");
    CHECK_THAT(m, Contains("key 'gas.linear_solver'") && Contains("'lu': must be one of automatic, cholesky, iccg"));
  }
  SECTION("one_way_max_cycles below 2") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\ncoupling = \"one-way\"\none_way_max_cycles = 1\n");
    CHECK_THAT(m, Contains("key 'gas.one_way_max_cycles': 1: must be at least 2"));
  }
}

TEST_CASE("gas scene: a bad grid is an input error", "[gas][scene]") {
  SECTION("a zero cell count") {
    const auto m = input_error(box_scene + "[gas]\ncells = [4, 0, 4]\n");
    CHECK_THAT(m, Contains("key 'gas.cells': component 2 is 0: must be at least 1"));
  }
  SECTION("a negative cell count") {
    const auto m = input_error(box_scene + "[gas]\ncells = [-3, 4, 4]\n");
    CHECK_THAT(m, Contains("key 'gas.cells': component 1 is -3: must be at least 1"));
  }
  SECTION("cell counts that are not integers") {
    const auto m = input_error(box_scene + "[gas]\ncells = [4, 4.5, 4]\n");
    CHECK_THAT(m, Contains("key 'gas.cells': expected an array of three integers"));
  }
  SECTION("a cell_size that does not divide the box") {
    const auto m = input_error(box_scene + "[gas]\ncell_size = [0.5e-3, 0.7e-3, 1e-3]\n");
    CHECK_THAT(m, Contains("key 'gas.cell_size'"));
    CHECK_THAT(m, Contains("axis y"));
    CHECK_THAT(m, Contains("length " + nvs::format_double(4e-3) + " m"));
    CHECK_THAT(m, Contains("cell size " + nvs::format_double(0.7e-3) + " m"));
    CHECK_THAT(m, Contains(nvs::format_double(4e-3 / 0.7e-3)));
    CHECK_THAT(m, Contains("not a whole number of cells"));
  }
  SECTION("a cell_size larger than the box") {
    const auto m = input_error(box_scene + "[gas]\ncell_size = [0.5e-3, 0.5e-3, 20e-3]\n");
    CHECK_THAT(m, Contains("axis z"));
    CHECK_THAT(m, Contains(nvs::format_double(12e-3 / 20e-3)));
  }
  SECTION("a non-positive cell_size") {
    const auto m = input_error(box_scene + "[gas]\ncell_size = [0.5e-3, 0.0, 1e-3]\n");
    CHECK_THAT(m, Contains("key 'gas.cell_size': component 2 is 0: must be positive"));
  }
  SECTION("both cells and cell_size") {
    const auto m = input_error(box_scene + "[gas]\ncells = [2, 2, 2]\ncell_size = [1e-3, 1e-3, 1e-3]\n");
    CHECK_THAT(m, Contains("either 'cells' or 'cell_size', not both"));
  }
  SECTION("neither cells nor cell_size") {
    const auto m = input_error(box_scene + "[gas]\nviscosity = 1e-5\n");
    CHECK_THAT(m, Contains("key 'gas.cells': missing"));
    CHECK_THAT(m, Contains("cell_size"));
  }
  SECTION("[gas] without [box]") {
    const auto m = input_error("t_end = 0.01\n[[particle]]\nposition = [0.0, 0.0, 1e-3]\ndiameter = 1e-3\n"
                               "[gas]\ncells = [2, 2, 2]\n");
    CHECK_THAT(m, Contains("scene.toml:5: table [gas]: the gas needs a [box] to fill"));
  }
}

TEST_CASE("gas scene: bad sides are input errors naming the side", "[gas][scene]") {
  const std::string gas = box_scene + "[gas]\ncells = [2, 2, 2]\n[gas.sides]\n";
  SECTION("an unknown side kind") {
    const auto m = input_error(gas + "x_low = { kind = \"wall\" }\n");
    CHECK_THAT(m, Contains("key 'gas.sides.x_low.kind'"));
    CHECK_THAT(m, Contains("'wall': must be one of"));
    CHECK_THAT(m, Contains("periodic"));
  }
  SECTION("a lone periodic side") {
    const auto m = input_error(gas + "y_high = { kind = \"periodic\" }\ny_low = { kind = \"free-slip\" }\n");
    CHECK_THAT(m, Contains("key 'gas.sides.y_high'"));
    CHECK_THAT(m, Contains("periodic sides come in pairs: y_high is periodic but y_low is free-slip"));
  }
  SECTION("a lone periodic side whose partner is left at its default") {
    const auto m = input_error(gas + "z_low = { kind = \"periodic\" }\n");
    CHECK_THAT(m, Contains("periodic sides come in pairs: z_low is periodic but z_high is no-slip"));
  }
  SECTION("a velocity on a no-slip side") {
    const auto m = input_error(gas + "z_low = { kind = \"no-slip\", velocity = [0.0, 0.0, 1.0] }\n");
    CHECK_THAT(m, Contains("key 'gas.sides.z_low.velocity'"));
    CHECK_THAT(m, Contains("only an inflow side takes a velocity (this side is no-slip)"));
  }
  SECTION("a velocity on a side of default kind") {
    const auto m = input_error(gas + "x_high = { velocity = [1.0, 0.0, 0.0] }\n");
    CHECK_THAT(m, Contains("key 'gas.sides.x_high.velocity'"));
  }
  SECTION("a pressure on an inflow side") {
    const auto m = input_error(gas + "z_low = { kind = \"inflow\", pressure = 1e5 }\n");
    CHECK_THAT(m, Contains("key 'gas.sides.z_low.pressure'"));
    CHECK_THAT(m, Contains("only a pressure side takes a pressure (this side is inflow)"));
  }
  SECTION("a non-positive side pressure") {
    const auto m = input_error(gas + "z_high = { kind = \"pressure\", pressure = 0.0 }\n");
    CHECK_THAT(m, Contains("key 'gas.sides.z_high.pressure': 0: must be positive"));
  }
  SECTION("an unknown key in a side") {
    const auto m = input_error(gas + "x_low = { kind = \"free-slip\", colour = \"red\" }\n");
    CHECK_THAT(m, Contains("key 'gas.sides.x_low.colour': unknown key"));
  }
  SECTION("an unknown side") {
    const auto m = input_error(gas + "w_low = { kind = \"free-slip\" }\n");
    CHECK_THAT(m, Contains("key 'gas.sides.w_low': unknown key"));
  }
  SECTION("a side that is not a table") {
    const auto m = input_error(gas + "x_low = \"periodic\"\n");
    CHECK_THAT(m, Contains("key 'gas.sides.x_low': expected a table"));
  }
}

TEST_CASE("gas scene: a bad [gas] table makes `nvs dem run` exit with status 2", "[gas][scene][cli]") {
  Sandbox box;
  const auto scene = box.write("scene.toml", box_scene + "[gas]\ncells = [2, 2, 2]\nclosure = \"darcy\"\n");
  const auto r = box.nvs("dem run " + quoted(scene) + " --out " + quoted(box.dir / "out"));
  require_input_error(r, {"gas.closure", "darcy"});
}
