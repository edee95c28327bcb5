// Long runs killed part-way (kill -9) go on from what they had written: a 1D and a 2D ensemble
// resumed with --resume give the uninterrupted run's records and statistics byte for byte (all but
// the wall time), and a DEM run restarted from its last checkpoint into its own folder ends in the
// uninterrupted run's state. Each run is killed after a time that is doubled until the kill lands
// while the run is under way with something written (it is machine-dependent; the comparisons are
// not). Then the resume's bad input.
#include "cli_sandbox.hpp"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <string>

using namespace nvs::test;
using Catch::Matchers::Contains;

namespace {

// Runs `nvs ARGS` and kills it with SIGKILL after `seconds`; true if it was killed.
bool run_killed_after(const std::string& args, double seconds, const fs::path& log) {
  const std::string command = "timeout -s KILL " + std::to_string(seconds) + " " + quoted(NVS_BINARY) + " " + args + " >" + quoted(log) +
                              " 2>&1";
  const int raw = std::system(command.c_str());
  return !(WIFEXITED(raw) && WEXITSTATUS(raw) == 0);
}

// Kills `args` (writing into `dir`) ever later until it dies with `written(dir)` true; false if it
// finished every time before a kill.
template <class Written>
bool interrupt(Sandbox& box, const std::string& args, const fs::path& dir, const Written& written) {
  for (double seconds = 0.2; seconds < 60.0; seconds *= 2.0) {
    fs::remove_all(dir);
    if (!run_killed_after(args, seconds, box.dir / "killed.log")) return false;
    if (written(dir)) return true;
  }
  return false;
}

bool has_finished_batch(const fs::path& dir) {
  if (!fs::is_directory(dir / "partial")) return false;
  for (const auto& entry : fs::directory_iterator(dir / "partial")) {
    if (entry.is_directory() && entry.path().extension() != ".writing") return true;
  }
  return false;
}

nlohmann::json without_wall_time(const fs::path& summary) {
  nlohmann::json j = nlohmann::json::parse(read_text(summary));
  j.erase("wall_time_s");
  return j;
}

}  // namespace

TEST_CASE("interrupted ensembles: --resume gives the uninterrupted run's records and statistics", "[coarsen1d][coarsen2d][cli]") {
  Sandbox box;
  struct Case {
    const char* name;
    std::string args;
    std::vector<std::string> same_files;
  };
  const Case cases[] = {
      {"1D", "coarsen1d ensemble --runs 1000 --heaps 60 --seed 11 --threads 1", {"merge_times.csv", "slope_counts.csv", "tau_N.csv", "N_of_t.csv"}},
      {"2D", "coarsen2d ensemble --runs 12 --heaps 9 --seed 5 --threads 1", {"merge_times.csv", "tau_N.csv", "N_of_t.csv"}},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const fs::path whole = box.dir / (std::string(c.name) + "-whole"), cut = box.dir / (std::string(c.name) + "-cut");
    REQUIRE(box.nvs(c.args + " --out " + quoted(whole)).status == 0);
    CHECK_FALSE(fs::exists(whole / "partial"));
    if (!interrupt(box, c.args + " --out " + quoted(cut), cut, has_finished_batch)) {
      WARN(c.name << ": the run finished before any kill; nothing to resume");
      continue;
    }
    const auto resumed = box.nvs("coarsen" + std::string(c.name[0] == '1' ? "1d" : "2d") + " ensemble --resume " + quoted(cut) + " --threads 2");
    INFO(resumed.err);
    REQUIRE(resumed.status == 0);
    for (const auto& file : c.same_files) {
      INFO(file);
      CHECK(read_text(cut / file) == read_text(whole / file));
    }
    CHECK(without_wall_time(cut / "summary.json") == without_wall_time(whole / "summary.json"));
    CHECK_FALSE(fs::exists(cut / "partial"));
  }
}

TEST_CASE("interrupted ensembles: what --resume refuses", "[coarsen1d][cli][input]") {
  Sandbox box;
  const auto none = box.nvs("coarsen1d ensemble --resume " + quoted(box.dir / "nothing"));
  CHECK(none.status == 2);
  CHECK_THAT(none.err, Contains("no unfinished ensemble"));
  const fs::path cut = box.dir / "cut";
  fs::create_directories(cut / "partial");
  box.write("cut/partial/journal.json", R"({"experiment": {}, "slots": 3, "batch_size": 1})");
  const auto mixed = box.nvs("coarsen1d ensemble --resume " + quoted(cut) + " --runs 5");
  CHECK(mixed.status == 2);
  CHECK_THAT(mixed.err, Contains("--runs") && Contains("not with --resume"));
  const auto again = box.nvs("coarsen1d ensemble --runs 5 --heaps 10 --seed 1 --out " + quoted(cut));
  CHECK(again.status == 2);
  CHECK_THAT(again.err, Contains("--resume"));
  const auto bad = box.nvs("coarsen1d ensemble --resume " + quoted(cut));
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Contains("journal.json"));
  const auto missing = box.nvs("coarsen1d ensemble --heaps 10 --seed 1 --out " + quoted(box.dir / "x"));
  CHECK(missing.status == 2);
  CHECK_THAT(missing.err, Contains("--runs"));
}

TEST_CASE("interrupted DEM run: restarted from its last checkpoint into its own folder, it ends as the whole run", "[dem][cli]") {
  Sandbox box;
  const auto scene = box.write("box.toml", R"(name = "killed test box"
t_end = 0.03
[material]
e_n = 0.8
e_t = 0.5
mu = 0.3
k_n = 20.0
[fill]
count = 400
diameter = 0.5e-3
lower = [0.0, 0.0, 0.0]
upper = [6e-3, 6e-3, 12e-3]
jitter = 0.5
velocity_sd = 0.05
seed = 9
[box]
lower = [0.0, 0.0, 0.0]
upper = [6e-3, 6e-3, 12e-3]
amplitude = [0.0, 0.0, 0.5e-3]
frequency = 30.0
[output]
checkpoint_every = 0.001
energy_every = 0.001
)");
  REQUIRE(box.nvs("dem run " + quoted(scene) + " --out " + quoted(box.dir / "whole") + " --no-snapshots").status == 0);
  const fs::path cut = box.dir / "cut";
  const bool killed = interrupt(box, "dem run " + quoted(scene) + " --out " + quoted(cut) + " --no-snapshots", cut,
                                [](const fs::path& dir) { return fs::exists(dir / "checkpoint.bin"); });
  if (!killed) {
    WARN("the run finished before any kill; nothing to restart");
    return;
  }
  const auto rest = box.nvs("dem run " + quoted(scene) + " --out " + quoted(cut) + " --no-snapshots --restart " + quoted(cut / "checkpoint.bin"));
  INFO(rest.err);
  REQUIRE(rest.status == 0);
  CHECK(read_text(cut / "checkpoint.bin") == read_text(box.dir / "whole" / "checkpoint.bin"));
}
