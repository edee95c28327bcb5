// The `nvs coarsen2d` command line (issue 3, "Command-line contract"), as a separate process:
// (1) `cells --json` has the contract keys per heap, equal to the library's values, and the
//     velocities are -C (Ic, Is) / I3;
// (2) `run --events` writes the header time,n_before,heap,into and one row per JSON event;
// (3) `ensemble` with 1 and 2 threads, and as shards 0/2 and 1/2 joined by `combine`, gives
//     byte-identical tau_N.csv, merge_times.csv and snapshots (of realisation 0); summary.json has
//     the fit keys;
// (3b) `run --snapshots`: the heaps at N0, N0/2, N0/4, N0/8, and cell polygons that tile the box;
// (3c) `work-precision`: both tables, errors falling with the tolerances, the reference checked;
// (4) bad input exits 2 naming the file and line or the option: a wrong header, an apex outside the
//     box, duplicate apexes, a non-positive or NaN height, one above 1e100, a bad --bc, a grid with
//     a non-square N0.
#include "cli_sandbox.hpp"
#include "coarsen2d/cell_integrals.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <map>

namespace {

using namespace nvs::test;
using nlohmann::json;

}  // namespace

TEST_CASE("coarsen2d CLI: cells and run follow the contract", "[coarsen2d][cli]") {
  Sandbox box;
  const fs::path init = box.write("three.csv", "x,y,h\n0.2,0.2,0.05\n0.7,0.3,0.25\n0.45,0.8,0.15\n");
  const Outcome cells = box.nvs("coarsen2d cells --init " + quoted(init) + " --C 2 --json");
  INFO(cells.err);
  REQUIRE(cells.status == 0);
  const json j = json::parse(cells.out);
  REQUIRE(j["heaps"].size() == 3);
  nvs::coarsen2d::ConeModel model;
  model.C = 2.0;
  const auto library = nvs::coarsen2d::cone_cells({{0.2, 0.2, 0.05}, {0.7, 0.3, 0.25}, {0.45, 0.8, 0.15}}, model);
  for (std::size_t i = 0; i < 3; ++i) {
    const json& h = j["heaps"][i];
    for (const char* key : {"id", "hidden", "area", "volume", "material", "Ic", "Is", "I3", "vx", "vy", "neighbours"}) {
      CHECK(h.contains(key));
    }
    CHECK(h["area"].get<double>() == library[i].area);
    CHECK(h["material"].get<double>() == library[i].material);
    CHECK(h["hidden"].get<bool>() == library[i].hidden);  // heap 0 lies under heap 1
    if (!library[i].hidden) CHECK(h["vx"].get<double>() == Approx(-2.0 * library[i].Ic / library[i].I3).epsilon(1e-15));
  }
  CHECK(j.contains("wall_time_s"));

  const fs::path events = box.dir / "events.csv";
  const Outcome run = box.nvs("coarsen2d run --heaps 9 --seed 4 --events " + quoted(events) + " --json");
  INFO(run.err);
  REQUIRE(run.status == 0);
  const json r = json::parse(run.out);
  const auto rows = csv_rows(read_text(events));
  REQUIRE(!rows.empty());
  CHECK(rows[0] == std::vector<std::string>{"time", "n_before", "heap", "into"});
  CHECK(rows.size() == r["events"].size() + 1);
}

TEST_CASE("coarsen2d CLI: ensembles do not depend on threads or shards", "[coarsen2d][cli]") {
  Sandbox box;
  const std::string spec = "coarsen2d ensemble --runs 4 --heaps 9 --seed 3 ";
  auto out = [&](const std::string& name) { return quoted(box.dir / name); };
  REQUIRE(box.nvs(spec + "--threads 1 --out " + out("one")).status == 0);
  REQUIRE(box.nvs(spec + "--threads 2 --out " + out("two")).status == 0);
  REQUIRE(box.nvs(spec + "--shard 0/2 --out " + out("s0")).status == 0);
  REQUIRE(box.nvs(spec + "--shard 1/2 --out " + out("s1")).status == 0);
  const Outcome combined = box.nvs("coarsen2d combine " + out("s0") + " " + out("s1") + " --out " + out("all") + " --json");
  REQUIRE(combined.status == 0);
  for (const char* file : {"tau_N.csv", "merge_times.csv", "N_of_t.csv", "snapshot_heaps.csv", "snapshot_cells.csv"}) {
    INFO(file);
    const std::string reference = read_text(box.dir / "one" / file);
    CHECK(!reference.empty());
      CHECK(read_text(box.dir / "two" / file) == reference);
    CHECK(read_text(box.dir / "all" / file) == reference);
  }
  CHECK(!fs::exists(box.dir / "s1" / "snapshot_heaps.csv"));  // realisation 0 is shard 0's
  CHECK(csv_rows(read_text(box.dir / "one" / "tau_N.csv"))[0] == std::vector<std::string>{"N", "mean_tau", "stderr", "count"});
  const json summary = json::parse(combined.out);
  for (const char* key : {"runs", "heaps", "exponent", "exponent_ci95", "fit_range", "wall_time_s"}) CHECK(summary.contains(key));
  require_input_error(box.nvs("coarsen2d combine " + out("s0") + " " + out("s0") + " --out " + out("x")), {"given twice"});
  require_input_error(box.nvs("coarsen2d combine " + out("s0") + " --out " + out("x")), {"1 of 2 shards"});
}

TEST_CASE("coarsen2d CLI: snapshots are the cells of the heaps at N0, N0/2, N0/4, N0/8", "[coarsen2d][cli]") {
  Sandbox box;
  REQUIRE(box.nvs("coarsen2d run --heaps 16 --seed 2 --snapshots " + quoted(box.dir / "snap")).status == 0);
  const auto heaps = csv_rows(read_text(box.dir / "snap" / "snapshot_heaps.csv"));
  const auto cells = csv_rows(read_text(box.dir / "snap" / "snapshot_cells.csv"));
  REQUIRE(heaps[0] == std::vector<std::string>{"snapshot", "t", "heap", "x", "y", "h", "vx", "vy"});
  REQUIRE(cells[0] == std::vector<std::string>{"snapshot", "t", "heap", "x", "y"});
  std::map<int, int> count;
  for (std::size_t r = 1; r < heaps.size(); ++r) ++count[std::stoi(heaps[r][0])];
  CHECK(count == std::map<int, int>{{0, 16}, {1, 8}, {2, 4}, {3, 2}});
  // Each cell's polygon (49 points per arc) encloses its share of the box: the shoelace areas of
  // one snapshot sum to the box's area, to the polygons' chord error (2.5e-4 here, falling as n^-2).
  std::map<std::pair<int, int>, std::vector<std::array<double, 2>>> polygons;
  for (std::size_t r = 1; r < cells.size(); ++r) {
    polygons[{std::stoi(cells[r][0]), std::stoi(cells[r][2])}].push_back({std::stod(cells[r][3]), std::stod(cells[r][4])});
  }
  std::map<int, double> total;
  for (const auto& [key, p] : polygons) {
    double twice = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const auto& a = p[k];
      const auto& b = p[(k + 1) % p.size()];
      twice += a[0] * b[1] - b[0] * a[1];
    }
    total[key.first] += 0.5 * twice;
  }
  for (const auto& [snapshot, area] : total) {
    INFO("snapshot " << snapshot);
    CHECK(area == Approx(1.0).epsilon(1e-3));
  }
}

TEST_CASE("coarsen2d CLI: work-precision writes both tables", "[coarsen2d][cli]") {
  Sandbox box;
  const Outcome wp = box.nvs("coarsen2d work-precision --cell-heaps 16 --heaps 9 --out " + quoted(box.dir / "wp") + " --json");
  REQUIRE(wp.status == 0);
  const auto cells = csv_rows(read_text(box.dir / "wp" / "cells_work_precision.csv"));
  const auto merges = csv_rows(read_text(box.dir / "wp" / "merge_work_precision.csv"));
  REQUIRE(cells[0] == std::vector<std::string>{"quadrature_points", "quadrature_tolerance", "max_relative_error", "seconds_per_call"});
  REQUIRE(merges[0] == std::vector<std::string>{"heights", "quadrature_points", "rtol", "max_relative_error", "wall_time_s",
                                                "steps", "rhs_evaluations", "matching_merges"});
  CHECK(cells.size() == 25);
  CHECK(merges.size() == 19);
  // The tightest quadrature tolerance and integrator tolerance are the most accurate of their rows.
  double loosest = 0.0, tightest = 1.0;
  for (std::size_t r = 1; r < cells.size(); ++r) {
    if (cells[r][0] != "16") continue;
    if (std::stod(cells[r][1]) == 1e-6) loosest = std::stod(cells[r][2]);
    if (std::stod(cells[r][1]) == 1e-15) tightest = std::stod(cells[r][2]);
  }
  CHECK(tightest < 1e-12);
  CHECK(tightest < 1e-3 * loosest);
  const json summary = json::parse(wp.out);
  CHECK(summary["reference_newton_difference"].get<double>() < 1e-8);
}

TEST_CASE("coarsen2d CLI: bad input exits 2 and names the value", "[coarsen2d][cli][input]") {
  Sandbox box;
  auto cells = [&](const std::string& name, const std::string& text) {
    const fs::path file = box.write(name, text);
    return std::pair{box.nvs("coarsen2d cells --init " + quoted(file)), file.string()};
  };
  {
    const auto [o, file] = cells("header.csv", "x,y\n0.5,0.5\n");
    require_input_error(o, {file + ":1"});
  }
  {
    const auto [o, file] = cells("outside.csv", "x,y,h\n0.5,0.5,0.1\n1.5,0.5,0.1\n");
    require_input_error(o, {file + ":3", "outside the box"});
  }
  {
    const auto [o, file] = cells("duplicate.csv", "x,y,h\n0.5,0.5,0.1\n0.5,0.5,0.2\n");
    require_input_error(o, {file + ":3", "duplicates"});
  }
  {
    const auto [o, file] = cells("negative.csv", "x,y,h\n0.5,0.5,-0.1\n");
    require_input_error(o, {file + ":2", "h = -0.1"});
  }
  {
    const auto [o, file] = cells("nan.csv", "x,y,h\n0.5,nan,0.1\n");
    require_input_error(o, {file + ":2"});
  }
  {
    // Its Apollonius weight h / tan(alpha) was infinite: CGAL's predicates never returned.
    const auto [o, file] = cells("towering.csv", "x,y,h\n0.2,0.2,0.06\n0.7,0.25,1e308\n");
    require_input_error(o, {file + ":3", "h = 1e+308"});
  }
  require_input_error(box.nvs("coarsen2d cells --init " + quoted(box.dir / "absent.csv")), {"absent.csv"});
  require_input_error(box.nvs("coarsen2d run --heaps 10 --seed 1"), {"--heaps = 10", "perfect square"});
  require_input_error(box.nvs("coarsen2d run --heaps 9 --seed 1 --bc mirror"), {"--bc = mirror"});
  require_input_error(box.nvs("coarsen2d run --heaps 9 --seed 1 --box 0"), {"--box = 0"});
  const std::string out = " --out " + quoted(box.dir / "e");
  require_input_error(box.nvs("coarsen2d ensemble --runs 0 --heaps 9 --seed 1" + out), {"--runs = 0"});
  require_input_error(box.nvs("coarsen2d ensemble --runs 2 --heaps 10 --seed 1" + out), {"--heaps = 10"});
  require_input_error(box.nvs("coarsen2d ensemble --runs 2 --heaps 9 --seed 1 --shard 2/2" + out), {"--shard '2/2'"});
  require_input_error(box.nvs("coarsen2d ensemble --runs 2 --heaps 9 --seed 1 --fit-range 5" + out), {"--fit-range '5'"});
}
