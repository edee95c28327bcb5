// The `nvs coarsen1d` command line (issue 2, "Command-line contract"; docs/design.md section 3), run
// as a separate process (NVS_BINARY) on files in a fresh temporary folder:
// (1) bad input: missing --init file, wrong header, negative / zero / NaN slope length, unknown
//     integrator, a length beyond 1e100, --heaps 0, --runs 0, malformed --fit-range, unknown option, and a ring --init file
//     whose sums of l and r differ: exit status 2 and a stderr message naming the offending file and
//     line, or option and value (and, for the ring, both sums);
// (2) `nvs --help` and `nvs coarsen1d --help` exit 0 and name the module and its verbs;
// (3) `run --json` has the contract keys, and its events and final state equal those of
//     nvs::coarsen1d::simulate on the same input and integrator settings (same doubles: the CLI prints
//     round-trip decimals); `--events` writes the header time,n_before,heap,side,kind and one row
//     per JSON event; on the ring and between walls (so both kinds, merge and wall, occur);
// (4) `ensemble --runs 40 --heaps 30 --seed 7` with 1 thread, with 2 threads, and as shards 0/2 and
//     1/2 joined by `combine`: byte-identical tau_N.csv and merge_times.csv; summary.json has the
//     contract keys and equals what --json prints; combine refuses a missing and a repeated shard.
// (5) combine refuses, naming merge_times.csv and its line, a record with more merges than N0 - 1
//     (one with N0 + 2 indexed the lifetimes beyond their table: a segmentation fault), and a
//     slope_counts.csv row whose N, bin or count is negative, fractional or beyond its range (each was
//     cast to an index before being checked).
// Figures are switched off (NVS_FIGURE_SCRIPTS points at a folder without scripts) to keep this fast.
#include "cli_sandbox.hpp"
#include "coarsen1d/simulate.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace nvs::coarsen1d;
using namespace nvs::test;

}  // namespace

TEST_CASE("coarsen1d CLI: bad input exits 2 and names the value", "[coarsen1d][cli]") {
  Sandbox box;
  const std::string good_init = quoted(box.write("good.csv", "l,r\n0.25,0.25\n0.25,0.25\n"));
  const std::string ensemble = "coarsen1d ensemble --heaps 10 --seed 1 --out " + quoted(box.dir / "ensemble");

  SECTION("missing --init file") {
    require_input_error(box.nvs("coarsen1d run --init " + quoted(box.dir / "absent.csv")), {"absent.csv"});
  }
  SECTION("header wrong") {
    const fs::path file = box.write("header.csv", "a,b\n0.5,0.5\n");
    require_input_error(box.nvs("coarsen1d run --init " + quoted(file)), {file.string() + ":1", "a,b"});
  }
  SECTION("negative length") {
    const fs::path file = box.write("negative.csv", "l,r\n0.3,0.2\n-0.1,0.2\n");
    require_input_error(box.nvs("coarsen1d run --bc walls --init " + quoted(file)), {file.string() + ":3", "-0.1"});
  }
  SECTION("zero length") {
    const fs::path file = box.write("zero.csv", "l,r\n0.5,0.25\n0.25,0\n");
    require_input_error(box.nvs("coarsen1d run --bc walls --init " + quoted(file)), {file.string() + ":3", "r = 0"});
  }
  SECTION("NaN length") {
    const fs::path file = box.write("nan.csv", "l,r\n0.5,0.5\nnan,0.5\n");
    require_input_error(box.nvs("coarsen1d run --bc walls --init " + quoted(file)), {file.string() + ":3", "nan"});
  }
  SECTION("a length whose cube overflows") {
    // It froze its heap (the flux read 0) or, larger, stopped the integrator on NaN (exit 3).
    const fs::path file = box.write("huge.csv", "l,r\n0.5,0.5\n1e200,0.5\n");
    require_input_error(box.nvs("coarsen1d run --bc walls --init " + quoted(file)), {file.string(), "heap 1 has l = 1e+200"});
  }
  SECTION("unknown integrator") {
    require_input_error(box.nvs("coarsen1d run --init " + good_init + " --integrator foo"), {"--integrator", "foo"});
  }
  SECTION("N0 < 1") {
    require_input_error(box.nvs("coarsen1d run --heaps 0 --seed 1"), {"--heaps", "0"});
    require_input_error(box.nvs("coarsen1d ensemble --runs 5 --heaps 0 --seed 1 --out " + quoted(box.dir / "e0")),
                        {"--heaps", "0"});
  }
  SECTION("runs < 1") {
    require_input_error(box.nvs(ensemble + " --runs 0"), {"--runs", "0"});
  }
  SECTION("malformed fit range") {
    require_input_error(box.nvs(ensemble + " --runs 5 --fit-range 3-50"), {"--fit-range", "3-50"});
    require_input_error(box.nvs(ensemble + " --runs 5 --fit-range 50:3"), {"--fit-range", "50:3"});
  }
  SECTION("unknown option") {
    require_input_error(box.nvs("coarsen1d run --init " + good_init + " --bogus 1"), {"--bogus"});
  }
  SECTION("ring --init file whose sums of l and r differ") {
    const fs::path file = box.write("open.csv", "l,r\n0.375,0.0625\n0.25,0.25\n");
    require_input_error(box.nvs("coarsen1d run --init " + quoted(file)), {file.string(), "0.625", "0.3125"});
  }
}

TEST_CASE("coarsen1d CLI: --help names the module and its verbs", "[coarsen1d][cli]") {
  Sandbox box;
  const Outcome top = box.nvs("--help");
  REQUIRE(top.status == 0);
  CHECK((top.out + top.err).find("coarsen1d") != std::string::npos);
  const Outcome module = box.nvs("coarsen1d --help");
  REQUIRE(module.status == 0);
  for (const std::string verb : {"run", "ensemble", "combine", "fit-c", "work-precision"}) {
    INFO("verb " << verb);
    CHECK((module.out + module.err).find(verb) != std::string::npos);
  }
}

TEST_CASE("coarsen1d CLI: run --json and --events follow the contract and match the library", "[coarsen1d][cli]") {
  Sandbox box;
  struct Case {
    std::string bc;
    Landscape landscape;
  };
  Landscape ring, walls;
  ring.l = {0.125, 0.0625, 0.1875, 0.125};
  ring.r = {0.0625, 0.25, 0.125, 0.0625};
  walls.l = {0.3, 0.15};
  walls.r = {0.1, 0.45};
  for (const Case& c : {Case{"periodic", ring}, Case{"walls", walls}}) DYNAMIC_SECTION(c.bc) {
    std::string init = "l,r\n";
    for (std::size_t i = 0; i < c.landscape.size(); ++i) {
      init += std::to_string(c.landscape.l[i]) + "," + std::to_string(c.landscape.r[i]) + "\n";
    }
    const fs::path init_file = box.write("init.csv", init), events_file = box.dir / "events.csv";
    const Outcome outcome = box.nvs("coarsen1d run --bc " + c.bc + " --init " + quoted(init_file) +
                                    " --integrator cvode-bdf --rtol 1e-10 --events " + quoted(events_file) + " --json");
    INFO("stderr: " << outcome.err);
    REQUIRE(outcome.status == 0);
    const nlohmann::json result = nlohmann::json::parse(outcome.out);
    REQUIRE(result.at("wall_time_s").is_number());
    REQUIRE(result.at("steps").is_number_integer());
    REQUIRE(result.at("rhs_evals").is_number_integer());
    REQUIRE(result.at("final").at("l").is_array());
    REQUIRE(result.at("final").at("r").is_array());

    ModelParams params;
    params.boundary = c.bc == "walls" ? Boundary::walls : Boundary::periodic;
    RunOptions options;
    options.integrator = IntegratorKind::cvode_bdf;
    options.rtol = 1e-10;
    const RunResult expected = simulate(c.landscape, params, options);
    const nlohmann::json& events = result.at("events");
    REQUIRE(events.size() == expected.events.size());
    REQUIRE(!events.empty());
    for (std::size_t k = 0; k < events.size(); ++k) {
      const MergeEvent& e = expected.events[k];
      CHECK(events[k].at("time").get<double>() == e.time);
      CHECK(events[k].at("n_before").get<int>() == e.n_before);
      CHECK(events[k].at("heap").get<int>() == e.heap);
      CHECK(events[k].at("side").get<std::string>() == to_string(e.side));
      CHECK(events[k].at("kind").get<std::string>() == to_string(e.kind));
    }
    const bool has_wall_event = std::any_of(events.begin(), events.end(), [](const nlohmann::json& e) {
      return e.at("kind") == "wall";
    });
    CHECK(has_wall_event == (c.bc == "walls"));
    CHECK(result["final"]["l"].get<std::vector<double>>() == expected.final_state.l);
    CHECK(result["final"]["r"].get<std::vector<double>>() == expected.final_state.r);

    const auto rows = csv_rows(read_text(events_file));
    REQUIRE(rows.size() == events.size() + 1);
    REQUIRE(rows[0] == std::vector<std::string>{"time", "n_before", "heap", "side", "kind"});
    for (std::size_t k = 0; k < events.size(); ++k) {
      const auto& row = rows[k + 1];
      REQUIRE(row.size() == 5);
      CHECK(std::stod(row[0]) == events[k]["time"].get<double>());
      CHECK(std::stoi(row[1]) == events[k]["n_before"].get<int>());
      CHECK(std::stoi(row[2]) == events[k]["heap"].get<int>());
      CHECK(row[3] == events[k]["side"].get<std::string>());
      CHECK(row[4] == events[k]["kind"].get<std::string>());
    }
  }
}

TEST_CASE("coarsen1d CLI: ensemble is identical for any thread count and shard split", "[coarsen1d][cli]") {
  Sandbox box;
  const std::string base = "coarsen1d ensemble --runs 40 --heaps 30 --seed 7 --fit-range 3:20 ";
  const fs::path one = box.dir / "threads1", two = box.dir / "threads2", shard0 = box.dir / "shard0",
                 shard1 = box.dir / "shard1", combined = box.dir / "combined";
  const Outcome single = box.nvs(base + "--threads 1 --json --out " + quoted(one));
  INFO("stderr: " << single.err);
  REQUIRE(single.status == 0);
  REQUIRE(box.nvs(base + "--threads 2 --out " + quoted(two)).status == 0);
  REQUIRE(box.nvs(base + "--threads 2 --shard 0/2 --out " + quoted(shard0)).status == 0);
  REQUIRE(box.nvs(base + "--threads 1 --shard 1/2 --out " + quoted(shard1)).status == 0);
  REQUIRE(box.nvs("coarsen1d combine " + quoted(shard0) + " " + quoted(shard1) + " --out " + quoted(combined)).status ==
          0);

  for (const std::string table : {"tau_N.csv", "merge_times.csv"}) {
    INFO(table);
    const std::string reference = read_text(one / table);
    REQUIRE(!reference.empty());
    CHECK(read_text(two / table) == reference);
    CHECK(read_text(combined / table) == reference);
  }

  const nlohmann::json summary = nlohmann::json::parse(read_text(one / "summary.json"));
  CHECK(nlohmann::json::parse(single.out) == summary);
  REQUIRE(summary.at("exponent").is_number());
  const auto ci = summary.at("exponent_ci95").get<std::vector<double>>();
  REQUIRE(ci.size() == 2);
  CHECK(ci[0] <= summary["exponent"].get<double>());
  CHECK(summary["exponent"].get<double>() <= ci[1]);
  CHECK(summary.at("fit_range") == nlohmann::json::array({3, 20}));
  CHECK(summary.at("runs") == 40);
  CHECK(summary.at("heaps") == 30);
  CHECK(summary.at("seed") == 7);
  CHECK(summary.at("wall_time_s").is_number());
  REQUIRE(summary.at("ks_exponential").is_object());
  CHECK(summary["ks_exponential"].contains("3"));

  require_input_error(box.nvs("coarsen1d combine " + quoted(shard0) + " --out " + quoted(box.dir / "partial")),
                      {"1 of 2"});
  require_input_error(box.nvs("coarsen1d combine " + quoted(shard0) + " " + quoted(shard0) + " " + quoted(shard1) +
                              " --out " + quoted(box.dir / "twice")),
                      {"shard 0", shard0.string()});
}

TEST_CASE("coarsen1d CLI: a realisation the solver gives up on is recorded and left out, through shards and combine", "[coarsen1d][cli]") {
  // The area model on a bed 0.003 L deep: some realisations reach the floor and their solver stops.
  Sandbox box;
  const std::string ensemble = "coarsen1d ensemble --runs 12 --heaps 20 --seed 1 --model area --bed-height 0.003 --threads 2";
  const auto whole = box.nvs(ensemble + " --out " + quoted(box.dir / "whole") + " --json");
  INFO(whole.err);
  REQUIRE(whole.status == 0);
  const auto summary = nlohmann::json::parse(whole.out);
  const auto failed = summary.at("failed_realisations");
  REQUIRE(failed.size() > 0);
  REQUIRE(failed.size() < 12);
  CHECK(summary.at("runs") == 12 - failed.size());
  CHECK_THAT(whole.err, Catch::Matchers::Contains("left out of every statistic"));
  // Realisation 0 is `run --seed 1`'s, with the ensemble's integrator and tolerance: alone it fails the same way, with exit 3.
  REQUIRE(failed.contains("0"));
  const auto alone = box.nvs("coarsen1d run --heaps 20 --seed 1 --model area --bed-height 0.003 --integrator nvs-dopri5 --rtol 1e-5");
  CHECK(alone.status == 3);
  CHECK_THAT(alone.err, Catch::Matchers::Contains(failed["0"].get<std::string>()));
  // Two shards combined record the same failures and give the same statistics.
  for (const char* shard : {"0/2", "1/2"}) {
    REQUIRE(box.nvs(ensemble + " --shard " + shard + " --out " + quoted(box.dir / (std::string("s") + shard[0]))).status == 0);
  }
  const auto combined = box.nvs("coarsen1d combine " + quoted(box.dir / "s0") + " " + quoted(box.dir / "s1") + " --out " +
                                quoted(box.dir / "combined") + " --json");
  REQUIRE(combined.status == 0);
  CHECK(nlohmann::json::parse(combined.out).at("failed_realisations") == failed);
  CHECK(read_text(box.dir / "combined" / "tau_N.csv") == read_text(box.dir / "whole" / "tau_N.csv"));
  CHECK(read_text(box.dir / "combined" / "slope_counts.csv") == read_text(box.dir / "whole" / "slope_counts.csv"));
}

namespace {

// Shards 0/2 and 1/2 of a 4-run ensemble of 5 heaps, for combine to read after a file is damaged.
void write_two_small_shards(Sandbox& box, const fs::path& shard0, const fs::path& shard1) {
  for (const auto& [shard, dir] : {std::pair{"0/2", shard0}, std::pair{"1/2", shard1}}) {
    REQUIRE(box.nvs("coarsen1d ensemble --runs 4 --heaps 5 --seed 1 --threads 1 --shard " + std::string(shard) +
                    " --out " + quoted(dir)).status == 0);
  }
}

}  // namespace

TEST_CASE("coarsen1d CLI: combine refuses a merge_times.csv record with more merges than N0 - 1", "[coarsen1d][cli][input]") {
  Sandbox box;
  const fs::path shard0 = box.dir / "shard0", shard1 = box.dir / "shard1";
  write_two_small_shards(box, shard0, shard1);
  const auto merges = shard0 / "merge_times.csv";
  std::string text = read_text(merges);
  const auto first_record = text.find('\n') + 1;
  REQUIRE(text.compare(first_record, 4, "0,4,") == 0);  // realisation 0, all 4 merges of 5 heaps
  // Seven merges of five heaps: the seventh's lifetime was stored at N = -1.
  text.replace(first_record, text.find('\n', first_record) - first_record, "0,7,0.1,0.2,0.3,0.4,0.5,0.6,0.7");
  box.write("shard0/merge_times.csv", text);
  require_input_error(box.nvs("coarsen1d combine " + quoted(shard0) + " " + quoted(shard1) + " --out " + quoted(box.dir / "combined")),
                      {merges.string() + ":2", "7 merges, but 5 heaps merge at most 4 times"});
}

TEST_CASE("coarsen1d CLI: combine refuses a slope_counts.csv row out of range, naming the file and line", "[coarsen1d][cli][input]") {
  Sandbox box;
  const fs::path shard0 = box.dir / "shard0", shard1 = box.dir / "shard1";
  write_two_small_shards(box, shard0, shard1);
  const auto counts = shard0 / "slope_counts.csv";
  const std::string original = read_text(counts);
  const auto first_row = original.find('\n') + 1;
  const auto row_end = original.find('\n', first_row);
  for (const std::string row : {"-1,0,1", "2.5,0,1", "6,0,1", "2,1e300,1", "2,0,-3", "2,0,1e30", "2,0,nan"}) {
    DYNAMIC_SECTION(row) {
      std::string text = original;
      text.replace(first_row, row_end - first_row, row);
      box.write("shard0/slope_counts.csv", text);
      require_input_error(box.nvs("coarsen1d combine " + quoted(shard0) + " " + quoted(shard1) + " --out " +
                                  quoted(box.dir / "combined")),
                          {counts.string() + ":2"});
    }
  }
}
