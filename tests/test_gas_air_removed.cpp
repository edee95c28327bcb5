// The air removed (thesis section 3.3: a formed heap decays once the gas is gone): a checkpoint of a
// run with air restarted in the scene's vacuum twin. Refused unless asked with --drop-gas; asked,
// the particles go on in vacuum with the gas's work so far kept in the energy budget (it is the
// checkpointed run's, unchanged), and the budget still closes.
#include "air_box_scene.hpp"
#include "cli_sandbox.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

using namespace nvs::test;
using Catch::Matchers::Contains;

namespace {

// The shared air box, still, with its [gas] table cut out: the vacuum twin.
std::string vacuum_twin(const std::string& air) {
  const auto gas = air.find("[gas]"), output = air.find("[output]");
  return air.substr(0, gas) + air.substr(output);
}

}  // namespace

TEST_CASE("gas dropped on restart: a checkpoint with air goes on in the vacuum twin only with --drop-gas", "[gas][cli][input]") {
  Sandbox box;
  const std::string air = air_box_scene("", "");
  const auto air_file = box.write("air.toml", air);
  const auto vacuum_file = box.write("vacuum.toml", vacuum_twin(air));
  const auto half = box.nvs("dem run " + quoted(air_file) + " --out " + quoted(box.dir / "half") + " --t-end 0.002 --json");
  INFO(half.err);
  REQUIRE(half.status == 0);
  const auto with_air = nlohmann::json::parse(half.out)["energy_end"];
  REQUIRE(with_air["gas_work"].get<double>() != 0.0);
  const std::string checkpoint = quoted(box.dir / "half" / "checkpoint.bin");

  const auto refused = box.nvs("dem run " + quoted(vacuum_file) + " --out " + quoted(box.dir / "r") + " --restart " + checkpoint);
  CHECK(refused.status == 2);
  CHECK_THAT(refused.err, Contains("checkpoint.bin") && Contains("holds a gas") && Contains("--drop-gas"));

  const auto dropped = box.nvs("dem run " + quoted(vacuum_file) + " --out " + quoted(box.dir / "d") + " --restart " + checkpoint +
                               " --drop-gas --json");
  INFO(dropped.err);
  REQUIRE(dropped.status == 0);
  const auto j = nlohmann::json::parse(dropped.out);
  CHECK_FALSE(j.contains("gas"));
  CHECK(j["t_start"].get<double>() == Approx(0.002).epsilon(1e-9));
  CHECK(j["energy_end"]["gas_work"].get<double>() == with_air["gas_work"].get<double>());
  // The budget at the drop is the air run's own; from there on nothing but contacts, walls and
  // gravity acts, and it closes to a tenth of what the contacts dissipate meanwhile (the time
  // step's error is 5 % of it here).
  CHECK(j["energy_start"]["balance"].get<double>() == Approx(with_air["balance"].get<double>()).epsilon(1e-12));
  const double dissipated = j["energy_end"]["dissipated"].get<double>() - j["energy_start"]["dissipated"].get<double>();
  REQUIRE(dissipated > 0.0);
  CHECK(std::abs(j["energy_end"]["balance"].get<double>() - j["energy_start"]["balance"].get<double>()) < 0.1 * dissipated);

  const auto on_air = box.nvs("dem run " + quoted(air_file) + " --out " + quoted(box.dir / "a") + " --restart " + checkpoint + " --drop-gas");
  CHECK(on_air.status == 2);
  CHECK_THAT(on_air.err, Contains("air.toml") && Contains("vacuum twin"));
  const auto alone = box.nvs("dem run " + quoted(vacuum_file) + " --out " + quoted(box.dir / "n") + " --drop-gas");
  CHECK(alone.status == 2);
  CHECK_THAT(alone.err, Contains("--drop-gas") && Contains("--restart"));
}
