// The DEM engine against independent values: the damped-oscillator solution for the restitution
// convention, analytic rolling, energy conservation and the energy budget, a brute-force pair
// search (and the threaded build against the serial one), the Navier series of plate_mechanics,
// the lab frame against the box frame, the angle of repose's surface analysis on a heap of known
// flanks, and the removal of beads that leave the plate against their free-flight energy; and the
// engine's AVX-512 rows against its scalar loop.
#include "dem_reference/checkpoint.hpp"
#include "dem_reference/contact_parameters.hpp"
#include "dem_reference/flexible_plate.hpp"
#include "dem_reference/neighbour_list.hpp"
#include "dem_reference/scene.hpp"
#include "dem_reference/scene_file.hpp"
#include "plate_mechanics/deflection.hpp"
#include "common/units.hpp"
#include "plate_mechanics/materials.hpp"
#include "validation/angle_of_repose.hpp"
#include "validation/dem_validation.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <numbers>
#include <random>
#include <set>
#include <string_view>

using namespace nvs;
using namespace nvs::dem;

namespace {

// The particles whose position, velocity or angular velocity differ in any bit between two runs.
std::size_t differing_particles(const Particles& a, const Particles& b) {
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool same = a.x[i] == b.x[i] && a.y[i] == b.y[i] && a.z[i] == b.z[i] && a.vx[i] == b.vx[i] &&
                      a.vy[i] == b.vy[i] && a.vz[i] == b.vz[i] && a.wx[i] == b.wx[i] && a.wy[i] == b.wy[i] &&
                      a.wz[i] == b.wz[i];
    if (!same) ++differing;
  }
  return differing;
}

// Beads of 0.5 mm poured into a closed box of width x width x 2 width with friction and damping.
Scene poured_bed(std::size_t beads, double width) {
  Scene s;
  s.t_end = 1.0;
  s.material = {2500.0, 0.7, 0.5, 0.3, std::nullopt, 0.05, 0.5};
  s.fill = FillSpec{beads, 0.5e-3, 0.05e-3, 2.0, {0, 0, 0}, {width, width, 2.0 * width}, {}, 0.5, 0.02, 7};
  s.box = BoxSpec{{0, 0, 0}, {width, width, 2.0 * width}, false, {}, false};
  return s;
}

}  // namespace

TEST_CASE("restitution convention: the damped oscillator rebounds with e_n", "[dem][contact]") {
  // A linear oscillator with damping ratio zeta rebounds after half a damped period with
  // e = exp(-pi zeta / sqrt(1 - zeta^2)); the convention's eta_n = 2 sqrt(m k) beta has zeta = beta.
  for (const double e : {0.3, 0.5, 0.9, 0.99, 1.0}) {
    const double zeta = restitution_damping_factor(e);
    CHECK(std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta)) == Approx(e).epsilon(1e-14));
  }
  const ContactMaterial m{0.9, 0.33, 0.2, 100.0};
  const double ln_n = std::log(0.9), ln_t = std::log(0.33), pi2 = std::numbers::pi * std::numbers::pi;
  CHECK(tangential_stiffness(m) == Approx(2.0 / 7.0 * 100.0 * (pi2 + ln_t * ln_t) / (pi2 + ln_n * ln_n)).epsilon(1e-14));
  // Damped half period pi / sqrt(k/m - (eta/2m)^2).
  const double meff = 1e-7, eta = 2.0 * std::sqrt(meff * m.k_n) * restitution_damping_factor(0.9);
  CHECK(contact_time(m, meff) ==
        Approx(std::numbers::pi / std::sqrt(m.k_n / meff - std::pow(eta / (2.0 * meff), 2))).epsilon(1e-12));
}

TEST_CASE("restitution: head-on impacts give e_n within 0.5 %, sticking impacts e_t", "[dem][validation]") {
  for (const double e : {0.5, 0.9, 0.99}) {
    const auto r = validation::validate_restitution(e, 0.33, 50.0);
    INFO("e_n = " << e << ": particle-particle " << r.e_particle_particle << ", wall " << r.e_particle_wall);
    CHECK(std::abs(r.e_particle_particle - e) / e < 5e-3);
    CHECK(std::abs(r.e_particle_wall - e) / e < 5e-3);
    CHECK(std::abs(r.e_t_measured - 0.33) / 0.33 < 0.05);
    CHECK(r.max_overlap_fraction <= 0.05);
  }
  // Second order in the time step: four times the steps per contact, a sixteenth of the error.
  const auto coarse = validation::validate_restitution(0.5, 0.33, 25.0), fine = validation::validate_restitution(0.5, 0.33, 100.0);
  CHECK(std::abs(fine.e_particle_wall - 0.5) < std::abs(coarse.e_particle_wall - 0.5) / 10.0);
}

TEST_CASE("rolling down an incline at (5/7) g sin(theta)", "[dem][validation]") {
  for (const double angle : {10.0, 20.0, 30.0}) {
    const auto r = validation::validate_rolling(angle, 50.0);
    CHECK(r.a_measured == Approx(r.a_theory).epsilon(1e-2));
    CHECK(r.slip_velocity < 1e-6);
  }
}

TEST_CASE("energy: a settled elastic frictionless bed conserves its total energy", "[dem][validation]") {
  const auto r = validation::validate_energy(20000, 300, 50.0, 1);
  INFO("relative drift " << r.relative_drift << ", relative to kinetic + stored " << r.drift_of_kinetic);
  CHECK(r.relative_drift < 1e-5);
  CHECK(r.contacts_settled > 300);
}

TEST_CASE("energy budget: what a damped impact loses is what the dashpots dissipated", "[dem][energy]") {
  // A bead hits a wall at v in zero gravity with e_n = 0.6: it must lose (1 - e^2) m v^2 / 2, and
  // the engine's dissipated-energy counter is accumulated independently, contact by contact.
  Scene s;
  s.gravity = {};
  s.t_end = 1.0;
  s.material.e_n = 0.6;
  s.particles = {{{0, 0, 0.6e-3}, {0, 0, -1.0}, {}, 1e-3}};
  s.planes = {{{0, 0, 0}, {0, 0, 1}, {}}};
  // The counter's error is second order in the step: 1.4e-3 at 50 steps per contact, 8e-5 at 200.
  s.steps_per_contact = 200.0;
  DerivedParameters d;
  auto sim = build_simulation(s, 1, &d);
  sim->advance(std::llround(6.0 * d.contact_time / d.time_step));
  const auto e = sim->energy();
  const double m = sim->particles().mass[0];
  const double v_out = sim->particles().vz[0];
  CHECK(e.dissipated == Approx(0.5 * m * (1.0 - v_out * v_out)).epsilon(2e-4));
  CHECK(e.balance() == Approx(0.5 * m).epsilon(2e-4));
}

TEST_CASE("neighbour list: every pair within the cut-off, and only those, against brute force", "[dem][neighbours]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 0.02), rad(0.2e-3, 0.4e-3);
  Particles p;
  for (int i = 0; i < 600; ++i) p.add({u(rng), u(rng), 0.5 * u(rng)}, {}, {}, rad(rng), 2500.0);
  const double skin = 0.05e-3;
  NeighbourList nl;
  nl.build(p, skin, {});
  std::set<std::pair<std::uint32_t, std::uint32_t>> listed, expected;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) listed.insert({i, nl.partner[q]});
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double d = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i], p.z[j] - p.z[i]);
      if (d < p.radius[i] + p.radius[j] + skin) expected.insert({i, j});
    }
  }
  CHECK(listed == expected);
  CHECK(!expected.empty());
  // The outer half of the skin, which the adaptive skin reads, counted by brute force too.
  std::size_t outer = 0;
  for (const auto& [i, j] : expected) {
    const double d = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i], p.z[j] - p.z[i]);
    if (d >= p.radius[i] + p.radius[j] + 0.5 * skin) ++outer;
  }
  CHECK(nl.outer_shell_pairs == outer);
  CHECK(outer > 0);
  // The transposed index lists each pair once under its second particle.
  std::size_t columns = 0;
  for (std::uint32_t j = 0; j < p.size(); ++j) {
    for (std::uint32_t k = nl.column_start[j]; k < nl.column_start[j + 1]; ++k) {
      CHECK(nl.partner[nl.column_pair[k]] == j);
      ++columns;
    }
  }
  CHECK(columns == listed.size());
  // Springs carried over from a history, and the same list when the rows are built on three
  // threads (in chunks joined in order).
  std::vector<PairHistory> history;
  std::size_t k = 0;
  for (const auto& [i, j] : expected) {
    if (k++ % 3 == 0) history.push_back({i, j, {1e-6 * (i + 1), -2e-6, 3e-7 * j}});
  }
  NeighbourList serial, threaded;
  serial.build(p, skin, history);
  WorkerTeam team(3);
  threaded.build(p, skin, history, &team);
  std::size_t carried = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t q = serial.row_start[i]; q < serial.row_start[i + 1]; ++q) {
      const auto h = std::find_if(history.begin(), history.end(), [&](const PairHistory& e) { return e.i == i && e.j == serial.partner[q]; });
      if (h == history.end()) continue;
      CHECK(serial.stretch[q].x == h->stretch.x);
      CHECK(serial.stretch[q].y == h->stretch.y);
      CHECK(serial.stretch[q].z == h->stretch.z);
      ++carried;
    }
  }
  CHECK(carried == history.size());
  CHECK(threaded.row_start == serial.row_start);
  CHECK(threaded.partner == serial.partner);
  CHECK(threaded.column_start == serial.column_start);
  CHECK(threaded.column_pair == serial.column_pair);
  CHECK(threaded.outer_shell_pairs == serial.outer_shell_pairs);
  bool same_springs = threaded.stretch.size() == serial.stretch.size();
  for (std::size_t q = 0; same_springs && q < serial.stretch.size(); ++q) {
    same_springs = threaded.stretch[q].x == serial.stretch[q].x && threaded.stretch[q].y == serial.stretch[q].y &&
                   threaded.stretch[q].z == serial.stretch[q].z;
  }
  CHECK(same_springs);
}

TEST_CASE("adaptive skin: thinner lists in a settled bed, the same motion as the fixed skin", "[dem][neighbours]") {
  // 400 beads poured into a closed box with friction and damping, then run on: each list's skin is
  // chosen from how long the last one lasted. The forces must be those of a fixed-skin list: a pair
  // that came within contact while missing from a list would change the motion far beyond the
  // rounding, which the different particle order changes.
  auto scene = [](bool adaptive) {
    Scene s = poured_bed(400, 4e-3);
    s.adaptive_skin = adaptive;
    return s;
  };
  DerivedParameters d;
  auto fixed = build_simulation(scene(false), 1, &d);
  auto adaptive = build_simulation(scene(true), 1, &d);
  auto largest_deviation = [&] {
    const Particles &a = fixed->particles(), &b = adaptive->particles();
    std::vector<std::size_t> at(a.size());
    for (std::size_t k = 0; k < b.size(); ++k) at[static_cast<std::size_t>(b.id[k])] = k;
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::size_t k = at[static_cast<std::size_t>(a.id[i])];
      worst = std::max(worst, std::hypot(a.x[i] - b.x[k], a.y[i] - b.y[k], a.z[i] - b.z[k]));
    }
    return worst;
  };
  const long long steps = std::llround(2e-3 / d.time_step);
  fixed->advance(steps);
  adaptive->advance(steps);
  INFO("after " << steps << " steps: " << adaptive->state().neighbour_builds << " builds (fixed skin "
                << fixed->state().neighbour_builds << "), skin " << adaptive->state().skin / d.skin << " of "
                << d.skin << " m, largest deviation " << largest_deviation() << " m");
  CHECK(adaptive->state().neighbour_builds > fixed->state().neighbour_builds);
  CHECK(largest_deviation() < 1e-12);
  CHECK(adaptive->energy().balance() == Approx(fixed->energy().balance()).epsilon(1e-12));
  // Settled (the beads land by 0.05 s), the bed keeps a thin list.
  adaptive->advance(std::llround(0.1 / d.time_step) - steps);
  INFO("at 0.1 s: skin " << adaptive->state().skin / d.skin << " of the largest");
  CHECK(adaptive->state().skin < 0.5 * d.skin);
}

// Hidden from the run of every test ([.]): tests/CMakeLists.txt registers it as a CTest entry of
// its own whose SKIP_RETURN_CODE is NVS_TEST_SKIP_EXIT_CODE (defined there), because without the
// rows both runs would take the scalar loop and the comparison could not fail, so CTest must show
// it skipped, not passed. A build has the rows when the DEM engine was compiled for a CPU with
// AVX-512 and FMA (rows_avx512.hpp; not with -DNVS_PORTABLE=ON). NVS_TEST_WITHOUT_VECTOR_ROWS=1 in
// the environment takes the skip path on a build that has them, to check that path.
TEST_CASE("vector rows: the end of a step on AVX-512 rows equals the scalar loop bit for bit", "[.][dem][threads][vector-rows]") {
  // The poured bed of the adaptive-skin test (friction, damping, walls, many contacts) on two
  // threads, so that some particles gather their reactions from the other thread's pairs; once
  // with the rows of eight particles (finish_rows.cpp), once with the scalar loop alone. The two
  // must give the same positions and velocities, not just close ones: the same operations in the
  // same order on each lane.
  const char* forced = std::getenv("NVS_TEST_WITHOUT_VECTOR_ROWS");
  const bool forced_skip = forced != nullptr && std::string_view(forced) == "1";
  if (!Simulation::has_vector_rows() || forced_skip) {
    std::printf("SKIPPED: %s: both runs would take the scalar loop\n",
                forced_skip ? "NVS_TEST_WITHOUT_VECTOR_ROWS=1" : "this build has no AVX-512 rows");
    std::fflush(stdout);
    // Catch2 2.x has no skip: the dedicated exit status is how CTest learns of it.
    std::_Exit(NVS_TEST_SKIP_EXIT_CODE);
  }
  const Scene s = poured_bed(400, 4e-3);
  DerivedParameters d;
  auto rows = build_simulation(s, 2, &d);
  auto scalar = build_simulation(s, 2, &d);
  scalar->set_vector_rows(false);
  // Into the pour, where the beads land and collide (the adaptive-skin test's 2 ms and more).
  const long long steps = std::llround(6e-3 / d.time_step);
  rows->advance(steps);
  scalar->advance(steps);
  REQUIRE(rows->particles().size() == scalar->particles().size());
  const std::size_t differing = differing_particles(rows->particles(), scalar->particles());
  INFO(steps << " steps, " << rows->energy().dissipated << " J dissipated");
  CHECK(rows->energy().dissipated > 0.0);
  CHECK(differing == 0);
  CHECK(rows->energy().balance() == scalar->energy().balance());
}

TEST_CASE("taken-over blocks: a thread that takes another's blocks changes no bit", "[dem][threads]") {
  // A poured bed like the vector-rows test's, three times as many beads (enough blocks for three
  // runs), on 2 and 3 threads with the first thread's run cut to a tenth of the work: it finishes
  // first at almost every step and takes over the second half of what is left of another run
  // (steal_blocks). Positions, velocities and the energy budget must equal those of one thread bit
  // for bit.
  const Scene s = poured_bed(1200, 6e-3);
  DerivedParameters d;
  auto one = build_simulation(s, 1, &d);
  const long long steps = std::llround(6e-3 / d.time_step);
  one->advance(steps);
  for (const unsigned threads : {2u, 3u}) {
    auto uneven = build_simulation(s, threads, &d);
    uneven->set_uneven_runs(true);
    uneven->advance(steps);
    REQUIRE(uneven->particles().size() == one->particles().size());
    const std::size_t differing = differing_particles(uneven->particles(), one->particles());
    INFO(threads << " threads, " << steps << " steps, " << uneven->steals() << " runs taken over");
    CHECK(uneven->steals() > steps / 10);
    CHECK(differing == 0);
    CHECK(uneven->energy().balance() == one->energy().balance());
  }
}

TEST_CASE("angle of repose: the flank fit recovers the slopes of a constructed heap", "[dem][validation]") {
  // A heap along x with flanks of 15 and 25 degrees, peak at x = 30 mm, 6 mm high: stacks of
  // touching beads at random x, each from the floor up to the surface height over its own x.
  constexpr double radius = 0.25e-3, peak_x = 0.03, peak_h = 6e-3;
  const double left = std::tan(15.0 * std::numbers::pi / 180.0), right = std::tan(25.0 * std::numbers::pi / 180.0);
  auto surface = [&](double x) { return std::max(0.0, peak_h - (x < peak_x ? left * (peak_x - x) : right * (x - peak_x))); };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> along(0.0, 0.06);
  Particles p;
  for (int k = 0; k < 4000; ++k) {
    const double x = along(rng), top = surface(x);
    if (top < 2.0 * radius) continue;
    for (double z = top - radius; z >= radius; z -= 2.0 * radius) p.add({x, 1e-3, z}, {}, {}, radius, 2500.0);
  }
  const auto r = validation::heap_flank_angles(p, 0.0, 0.06);
  CHECK(r.left_deg == Approx(15.0).margin(0.5));
  CHECK(r.right_deg == Approx(25.0).margin(0.5));
  CHECK(r.angle_deg == Approx(20.0).margin(0.5));
  CHECK(r.peak_height_m == Approx(peak_h).margin(0.2e-3));
  CHECK(r.left_columns >= 10);
  CHECK(r.right_columns >= 5);
}

TEST_CASE("shipped scenes: every file in data/scenes loads and builds", "[dem][input]") {
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(NVS_SOURCE_DIR) / "data" / "scenes")) {
    if (entry.path().extension() != ".toml") continue;
    INFO(entry.path().string());
    DerivedParameters d;
    CHECK_NOTHROW(build_simulation(load_scene(entry.path()), 1, &d));
    ++scenes;
  }
  CHECK(scenes >= 9);
}

TEST_CASE("flexible plate: self-weight bending equals plate_mechanics' Navier series", "[dem][plate]") {
  const auto steel = plate::material_or_error("steel", "test");
  const plate::Plate body{0.62, 0.62, 1e-3, steel.E, steel.nu, steel.rho, 0.0, plate::PlateKind::plate};
  FlexiblePlate surface;
  surface.bending = self_weight_bending(body, gravity_acceleration, 1e-9);
  for (const auto& [x, y] : {std::pair{0.31, 0.31}, std::pair{0.1, 0.45}, std::pair{0.05, 0.05}}) {
    const double w = plate::self_weight_deflection(body, x, y, 1e-12).w;
    CHECK(-surface.at(x, y, 0.0).height == Approx(w).epsilon(1e-6));
  }
  // The slopes are the derivatives of the height (central differences).
  const double h = 1e-6, x = 0.2, y = 0.4;
  const auto c = surface.at(x, y, 0.0);
  CHECK(c.slope_x == Approx((surface.at(x + h, y, 0).height - surface.at(x - h, y, 0).height) / (2 * h)).epsilon(1e-6));
  CHECK(c.slope_y == Approx((surface.at(x, y + h, 0).height - surface.at(x, y - h, 0).height) / (2 * h)).epsilon(1e-6));
}

TEST_CASE("departed beads: removed beyond the plate's rim, their energy kept, restart and threads bit for bit", "[dem][plate]") {
  // A 10 cm plate resonating at Gamma = 0.5 with nine beads resting on it, three flying out over its
  // rim (two within the first 5 ms, one at about 40 ms, after the checkpoint at 25 ms) and one beyond
  // the rim flying back in. Those leaving go the moment they are beyond the rim; having touched
  // nothing, they carry off exactly the energy they started with (velocity Verlet conserves it in free
  // flight). The one flying in lands on the plate and stays.
  Scene s;
  s.t_end = 1.0;
  s.plate = PlateSpec{0.1, 0.1, 1, 1, 50.0, 0.5, 0.0, 0.0, false, 1e-3, "steel"};
  for (int k = 0; k < 9; ++k) s.particles.push_back({{0.03 + 0.02 * (k % 3), 0.03 + 0.02 * (k / 3), 0.5e-3}, {}, {}, 1e-3});
  s.particles.push_back({{0.098, 0.05, 3e-3}, {0.5, 0.0, 0.1}, {0.0, 20.0, 0.0}, 1e-3});
  s.particles.push_back({{0.05, 0.099, 2e-3}, {0.1, 0.4, 0.0}, {}, 1e-3});
  s.particles.push_back({{0.102, 0.05, 4e-3}, {-0.4, 0.0, 0.2}, {}, 1e-3});
  s.particles.push_back({{0.05, 0.098, 10e-3}, {0.0, 0.05, 0.5}, {}, 1e-3});
  DerivedParameters d;
  auto sim = build_simulation(s, 1, &d);
  const Particles& start = sim->particles();
  double leaving_energy = 0.0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (start.id[i] != 9 && start.id[i] != 10 && start.id[i] != 12) continue;  // the list build has reordered the beads
    const Vec3 v = start.velocity(i), w = start.angular_velocity(i);
    leaving_energy += 0.5 * start.mass[i] * dot(v, v) + 0.5 / start.inv_inertia[i] * dot(w, w) - start.mass[i] * dot(s.gravity, start.position(i));
  }
  const double balance_start = sim->energy().balance();
  const long long half = std::llround(0.025 / d.time_step);
  sim->advance(half);
  const auto checkpoint = std::filesystem::temp_directory_path() / "nvs_test_departed.bin";
  write_checkpoint(checkpoint, *sim);
  CHECK(sim->state().removed_particles == 2);
  sim->advance(half);
  CHECK(sim->state().removed_particles == 3);
  REQUIRE(sim->particles().size() == 10);
  CHECK(sim->energy().removed == Approx(leaving_energy).epsilon(1e-12));
  bool inbound_stays = false;
  for (std::size_t i = 0; i < sim->particles().size(); ++i) inbound_stays = inbound_stays || sim->particles().id[i] == 11;
  CHECK(inbound_stays);
  // The budget closes with the removed energy in it: the beads on the plate have what they had
  // plus what the plate gave them less what the contacts dissipated, to the stepping error (1.4e-3
  // of the plate's work here; without the removed energy it would be off by 382 times that work).
  const auto e = sim->energy();
  INFO(std::setprecision(12) << "balance " << e.balance() << " J at the end against " << balance_start << " J; plate work " << e.boundary_work
                  << " J, dissipated " << e.dissipated << " J, removed " << e.removed << " J");
  CHECK(std::abs(e.balance() - balance_start) < 1e-2 * (e.boundary_work + e.dissipated));

  auto restarted = build_simulation(s, 1);
  restore_checkpoint(checkpoint, *restarted);
  CHECK(restarted->particles().size() == 11);  // two of the scene's 13 beads fewer
  restarted->advance(half);
  auto two_threads = build_simulation(s, 2);
  two_threads->advance(2 * half);
  for (const Simulation* other : {restarted.get(), two_threads.get()}) {
    REQUIRE(other->particles().size() == sim->particles().size());
    CHECK(other->particles().x == sim->particles().x);
    CHECK(other->particles().vz == sim->particles().vz);
    CHECK(other->particles().id == sim->particles().id);
    CHECK(other->state().removed_energy == sim->state().removed_energy);
  }
  std::filesystem::remove(checkpoint);
}

TEST_CASE("departed beads: a touching pair beyond the rim leaves only once it has parted", "[dem][plate]") {
  // Two beads beyond the rim, pressed together and flying outwards, in zero gravity: their spring
  // pushes them apart within a contact time; only then have they left for good.
  Scene s;
  s.t_end = 1.0;
  s.gravity = {};
  s.plate = PlateSpec{0.1, 0.1, 1, 1, 50.0, 0.5, 0.0, 0.0, false, 1e-3, "steel"};
  s.particles = {{{0.11, 0.05, 0.01}, {0.1, 0.0, 0.0}, {}, 1e-3}, {{0.11, 0.05, 0.01 + 0.99e-3}, {0.1, 0.0, 0.0}, {}, 1e-3}};
  DerivedParameters d;
  auto sim = build_simulation(s, 1, &d);
  sim->advance(2);
  CHECK(sim->particles().size() == 2);
  const double start = sim->energy().balance();  // with the spring's energy, counted from the first force pass
  sim->advance(std::llround(3.0 * d.contact_time / d.time_step));
  CHECK(sim->particles().size() == 0);
  CHECK(sim->state().removed_particles == 2);
  // What they carried off is what they had, less what the dashpots took while they parted.
  INFO("removed " << sim->energy().removed << " J, dissipated " << sim->energy().dissipated << " J");
  CHECK(sim->energy().removed + sim->energy().dissipated == Approx(start).epsilon(1e-3));
}

TEST_CASE("vibrating box: the box frame and the lab frame give the same motion", "[dem][boundaries]") {
  // A bead bouncing in a closed box shaken at Gamma = 2: integrated with moving walls in the lab, and
  // with fixed walls and gravity g - a_box(t) in the box's frame (where its velocity is relative to
  // the box). Positions relative to the box agree to the time-stepping error over a few bounces
  // (the motion is chaotic, so not for long).
  const double omega = 2.0 * std::numbers::pi * 20.0, amplitude = 2.0 * 9.81 / (omega * omega);
  auto scene = [&](bool box_frame) {
    Scene s;
    s.t_end = 1.0;
    s.material.e_n = 0.8;
    const double vz = box_frame ? -amplitude * omega : 0.0;
    s.particles = {{{2e-3, 2e-3, 3e-3}, {0.05, 0.0, vz}, {}, 1e-3}};
    s.box = BoxSpec{{0, 0, 0}, {4e-3, 4e-3, 8e-3}, false, {{0, 0, amplitude}, omega, 0.0}, box_frame};
    return s;
  };
  DerivedParameters d;
  auto lab = build_simulation(scene(false), 1, &d);
  auto frame = build_simulation(scene(true), 1, &d);
  const long long steps = std::llround(0.1 / d.time_step);
  lab->advance(steps);
  frame->advance(steps);
  const double box_z = scene(false).box->motion.displacement(lab->time()).z;
  CHECK(lab->particles().z[0] - box_z == Approx(frame->particles().z[0]).margin(2e-5));
  CHECK(lab->particles().x[0] == Approx(frame->particles().x[0]).margin(2e-5));
}

TEST_CASE("chladni-gravity: beads on the resonating plate follow the averaged theory", "[dem][validation][chladni]") {
  // 3 x 3 beads of thesis Fig. 6.5's setup (2 x 2 mode, 62 cm, 50 Hz, Gamma = 0.91) for 2 s: the DEM
  // positions agree with chladni_theory's cycle-averaged prediction to a few per cent of the
  // displacement (0.7 % for 15 x 15 beads over 5 s, docs/dem.md).
  validation::ChladniGravityOptions o;
  o.grid = 3;
  o.t_end = 2.0;
  const auto r = validation::validate_chladni_gravity(o);
  INFO("rms " << r.rms_error_m << " m of a mean displacement " << r.mean_displacement_m << " m");
  CHECK(r.rms_error_m < 0.05 * r.mean_displacement_m);
  CHECK(r.mean_displacement_m > 1e-3);
  CHECK(r.max_overlap_fraction < 0.05);
}
