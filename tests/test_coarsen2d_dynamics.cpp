// Dynamics of the 2D cone model (issue 3; thesis section 4.8; docs/design.md section 5):
// (1) a small heap approaching a larger one merges at an apex meeting: the merge time recorded at
//     merge distances 1e-3 L and 1e-4 L agrees to 1e-5 relative (the extrapolation to the meeting is
//     second order), the heights agree at the meeting, and the material is conserved;
// (2) material: conserved between merges to 1e-9 relative at every step (audited: the cells
//     recomputed at the heights the dynamics used), and in total through the merges of a 16-heap
//     run (the final materials sum to the initial ones), with either height method;
// (2b) the two height methods (index-reduced ODE, Newton per right-hand side) give the same merges
//     at the same times, to the sensitivity of the coarsening to the integrator's errors;
// (2c) N0 = 2,000: a short stretch of a random start keeps every heap's material;
// (2d) periodic boxes: three heaps merging across the box's corner do so at the times they do in
//     the middle of the box;
// (3) symmetric states stay put: four equal heaps on a square lattice do not move, a single heap
//     ends the run at once;
// (4) the drawn initial states: perturbed grid and random layout inside the box, no cone hidden,
//     the same for the same (seed, realisation) and different otherwise.
#include "coarsen2d/cone_dynamics.hpp"
#include "coarsen2d/initial_cones.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

namespace {

using namespace nvs::coarsen2d;

}  // namespace

TEST_CASE("coarsen2d run: a small heap meets a larger one", "[coarsen2d]") {
  const ConeModel model;
  const std::vector<Cone> pair{{0.4, 0.5, 0.10}, {0.6, 0.5, 0.14}};
  const HeightMethod method = GENERATE(HeightMethod::index_reduced, HeightMethod::newton);
  INFO(to_string(method));
  RunOptions coarse, fine;
  coarse.heights = fine.heights = method;
  fine.audit_steps = true;
  coarse.merge_distance = 1e-3;
  fine.merge_distance = 1e-4;
  const RunResult a = simulate_cones(pair, model, coarse), b = simulate_cones(pair, model, fine);
  REQUIRE(a.events.size() == 1);
  REQUIRE(b.events.size() == 1);
  CHECK(b.events[0].heap == 0);  // the smaller heap joins the larger
  CHECK(b.events[0].into == 1);
  CHECK(std::abs(a.events[0].time - b.events[0].time) < 1e-5 * b.events[0].time);
  CHECK(b.max_material_drift < 1e-9);
  REQUIRE(b.final_heaps.size() == 1);
  const double total = cone_cells(pair, model)[0].material + cone_cells(pair, model)[1].material;
  CHECK(b.final_heaps[0].material == Approx(total).epsilon(1e-14));
}

TEST_CASE("coarsen2d run: material is conserved between and through merges", "[coarsen2d]") {
  const ConeModel model;
  const std::vector<Cone> initial = initial_cones(16, Layout::grid, 5, 0, model);
  double total = 0.0;
  for (const auto& c : cone_cells(initial, model)) total += c.material;
  const HeightMethod method = GENERATE(HeightMethod::index_reduced, HeightMethod::newton);
  INFO(to_string(method));
  RunOptions options;
  options.heights = method;
  options.audit_steps = true;
  const RunResult r = simulate_cones(initial, model, options);
  CHECK(r.events.size() + r.final_heaps.size() == 16);
  CHECK(r.max_material_drift < 1e-9);
  double final_total = 0.0;
  for (const auto& h : r.final_heaps) final_total += h.material;
  CHECK(final_total == Approx(total).epsilon(1e-13));
  for (std::size_t k = 1; k < r.events.size(); ++k) CHECK(r.events[k].time >= r.events[k - 1].time);
}

TEST_CASE("coarsen2d run: the two height methods give the same merges", "[coarsen2d]") {
  const ConeModel model;
  const std::vector<Cone> initial = initial_cones(25, Layout::grid, 2, 0, model);
  RunOptions reduced, newton;
  reduced.rtol = newton.rtol = 1e-10;
  newton.heights = HeightMethod::newton;
  const RunResult a = simulate_cones(initial, model, reduced), b = simulate_cones(initial, model, newton);
  REQUIRE(a.events.size() == b.events.size());
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    INFO("merge " << k);
    CHECK(a.events[k].heap == b.events[k].heap);
    CHECK(a.events[k].into == b.events[k].into);
    CHECK(std::abs(a.events[k].time - b.events[k].time) < 1e-7 * b.events[k].time);  // measured 1.2e-8
  }
}

TEST_CASE("coarsen2d run: N0 = 2,000 keeps every heap's material", "[coarsen2d]") {
  const ConeModel model;
  const std::vector<Cone> initial = initial_cones(2000, Layout::random, 1, 0, model);
  const auto cells = cone_cells(initial, model);
  double area = 0.0;
  for (const auto& c : cells) area += c.area;
  CHECK(area == Approx(1.0).epsilon(1e-10));
  RunOptions options;
  options.t_end = 2e-6;  // a few steps: the time scale of one cell is L^2 / (N0 C) = 5e-4
  options.audit_steps = true;
  const RunResult r = simulate_cones(initial, model, options);
  CHECK(r.t_final == options.t_end);
  CHECK(r.steps > 0);
  CHECK(r.max_material_drift < 1e-9);
  REQUIRE(r.final_heaps.size() + r.events.size() == 2000);
  double moved = 0.0;
  for (const auto& h : r.final_heaps) {
    const Cone& start = initial[static_cast<std::size_t>(h.id)];
    moved = std::max(moved, std::hypot(h.cone.x - start.x, h.cone.y - start.y));
  }
  CHECK(moved > 0.0);
}

TEST_CASE("coarsen2d run: a periodic box is translation invariant", "[coarsen2d]") {
  // The same three heaps, once in the middle of the box and once shifted by half a box so that
  // they straddle the corner: the merges through the periodic boundary (nearest-image distances,
  // apexes wrapped into the box) happen at the same times.
  ConeModel model;
  model.bc = BoxBoundary::periodic;
  const std::vector<Cone> middle{{0.42, 0.5, 0.05}, {0.58, 0.52, 0.07}, {0.5, 0.36, 0.06}};
  std::vector<Cone> shifted = middle;
  for (Cone& c : shifted) c.x = std::fmod(c.x + 0.5, 1.0), c.y = std::fmod(c.y + 0.5, 1.0);
  RunOptions options;
  options.rtol = 1e-10;
  options.audit_steps = true;
  const RunResult a = simulate_cones(middle, model, options), b = simulate_cones(shifted, model, options);
  REQUIRE(a.events.size() == 2);
  REQUIRE(b.events.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(a.events[k].heap == b.events[k].heap);
    CHECK(a.events[k].into == b.events[k].into);
    CHECK(b.events[k].time == Approx(a.events[k].time).epsilon(1e-8));
  }
  CHECK(b.max_material_drift < 1e-9);
  REQUIRE(b.final_heaps.size() == 1);
  CHECK(b.final_heaps[0].cone.x >= 0.0);
  CHECK(b.final_heaps[0].cone.x < 1.0);
  CHECK(std::abs(separation(a.final_heaps[0].cone.x + 0.5, b.final_heaps[0].cone.x, model)) < 1e-6);
}

TEST_CASE("coarsen2d run: symmetric states stay put", "[coarsen2d]") {
  const ConeModel model;
  RunOptions options;
  options.t_end = 1.0;
  const std::vector<Cone> lattice{{0.25, 0.25, 0.1}, {0.75, 0.25, 0.1}, {0.25, 0.75, 0.1}, {0.75, 0.75, 0.1}};
  const RunResult r = simulate_cones(lattice, model, options);
  CHECK(r.events.empty());
  REQUIRE(r.final_heaps.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(std::abs(r.final_heaps[i].cone.x - lattice[i].x) < 1e-12);
    CHECK(std::abs(r.final_heaps[i].cone.y - lattice[i].y) < 1e-12);
    CHECK(std::abs(r.final_heaps[i].cone.h - lattice[i].h) < 1e-12);
  }
  const RunResult single = simulate_cones({{0.5, 0.5, 0.2}}, model, {});
  CHECK(single.events.empty());
  CHECK(single.t_final == 0.0);
}

TEST_CASE("coarsen2d initial states: inside the box, visible, reproducible", "[coarsen2d]") {
  const ConeModel model;
  for (Layout layout : {Layout::grid, Layout::random}) {
    const auto a = initial_cones(49, layout, 3, 7, model), b = initial_cones(49, layout, 3, 7, model);
    const auto c = initial_cones(49, layout, 3, 8, model);
    REQUIRE(a.size() == 49);
    CHECK(a[10].x == b[10].x);
    CHECK(a[10].h == b[10].h);
    CHECK(a[10].x != c[10].x);
    validate_cones(a, model, "drawn");
    for (const auto& cell : cone_cells(a, model)) {
      CHECK(!cell.hidden);
      CHECK(cell.material == Approx(cell.volume).epsilon(1e-12));  // no cell starts on the bare floor
    }
  }
  CHECK_THROWS(initial_cones(50, Layout::grid, 1, 0, model));
}
