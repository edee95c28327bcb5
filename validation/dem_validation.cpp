#include "validation/dem_validation.hpp"

#include "chladni_theory/trajectory_prediction.hpp"
#include "common/elapsed.hpp"
#include "common/random_streams.hpp"
#include "common/units.hpp"
#include "dem_reference/scene.hpp"
#include "dem_reference/vtk_output.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

namespace nvs::validation {

namespace {

using dem::Vec3;

constexpr double glass_density = 2500.0;  // kg/m^3
constexpr double bead_diameter = 1e-3;    // m
constexpr double impact_speed = 1.0;      // m/s, relative
constexpr int restitution_phases = 16;   // contact openings spread over one time step

std::size_t index_of(const dem::Particles& p, std::int64_t id) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.id[i] == id) return i;
  }
  return 0;
}

dem::Scene impact_scene(double e_n, double e_t, double mu, double steps_per_contact) {
  dem::Scene s;
  s.name = "impact";
  s.gravity = {};
  s.steps_per_contact = steps_per_contact;
  s.material.density = glass_density;
  s.material.e_n = e_n;
  s.material.e_t = e_t;
  s.material.mu = mu;
  s.material.impact_speed = impact_speed;
  s.t_end = 1.0;
  return s;
}

// Runs until the contact has ended and the particles separate: a few contact times.
void run_through_contact(dem::Simulation& sim, double contact_time) {
  sim.advance(std::llround(4.0 * contact_time / sim.settings().time_step));
}

}  // namespace

RestitutionResult validate_restitution(double e_n, double e_t, double steps_per_contact) {
  RestitutionResult r;
  r.e_input = e_n;
  r.e_t_input = e_t;
  r.steps_per_contact = steps_per_contact;
  // Each impact is repeated with the contact opening at `phases` points spread over one time step
  // (the error of a time-stepped contact depends on where in a step it opens); the worst is kept.
  const double gap0 = 0.01 * bead_diameter;  // they start just apart: the impact speed is the initial speed
  auto worst = [&](double measured, double current) {
    return std::abs(measured - e_n) > std::abs(current - e_n) ? measured : current;
  };
  r.e_particle_particle = r.e_particle_wall = e_n;
  r.e_t_measured = e_t;
  auto pair_scene = [&](double gap) {
    dem::Scene s = impact_scene(e_n, e_t, 0.2, steps_per_contact);
    s.particles = {{{-0.5 * bead_diameter - 0.5 * gap, 0, 0}, {0.5 * impact_speed, 0, 0}, {}, bead_diameter},
                   {{0.5 * bead_diameter + 0.5 * gap, 0, 0}, {-0.5 * impact_speed, 0, 0}, {}, bead_diameter}};
    return s;
  };
  // Oblique wall impact with a tangential speed far below mu times the normal one: the contact
  // sticks throughout and the contact point's tangential velocity reverses with e_t.
  constexpr double tangential_fraction = 0.01;
  constexpr double sticking_mu = 10.0;
  auto wall_scene = [&](double gap, double tangential, double mu) {
    dem::Scene s = impact_scene(e_n, e_t, mu, steps_per_contact);
    s.particles = {{{0, 0, 0.5 * bead_diameter + gap}, {tangential * impact_speed, 0, -impact_speed}, {}, bead_diameter}};
    s.planes = {{{0, 0, 0}, {0, 0, 1}, {}}};
    return s;
  };
  // Runs the impact whose contact opens at phase k / restitution_phases of a step.
  auto impact = [&](const auto& make_scene, int k) {
    const double dt = dem::derive_parameters(make_scene(gap0), dem::place_particles(make_scene(gap0))).time_step;
    const double gap = gap0 + impact_speed * dt * k / restitution_phases;
    dem::DerivedParameters d;
    auto sim = dem::build_simulation(make_scene(gap), 1, &d);
    sim->advance(std::llround(gap / impact_speed / d.time_step));
    run_through_contact(*sim, d.contact_time);
    r.max_overlap_fraction = std::max(r.max_overlap_fraction, sim->state().max_overlap_fraction);
    return sim;
  };
  for (int k = 0; k < restitution_phases; ++k) {
    {
      const auto sim = impact(pair_scene, k);
      const auto& p = sim->particles();
      const std::size_t a = index_of(p, 0), b = index_of(p, 1);
      r.e_particle_particle = worst((p.vx[b] - p.vx[a]) / impact_speed, r.e_particle_particle);
    }
    r.e_particle_wall = worst(impact([&](double g) { return wall_scene(g, 0.0, 0.2); }, k)->particles().vz[0] / impact_speed,
                              r.e_particle_wall);
    {
      const auto sim = impact([&](double g) { return wall_scene(g, tangential_fraction, sticking_mu); }, k);
      const auto& p = sim->particles();
      // Contact point at -R e_z: v_c = v + omega x (-R e_z), whose x component is v_x - R omega_y.
      const double measured = -(p.vx[0] - 0.5 * bead_diameter * p.wy[0]) / (tangential_fraction * impact_speed);
      r.e_t_measured = std::abs(measured - e_t) > std::abs(r.e_t_measured - e_t) ? measured : r.e_t_measured;
    }
  }
  return r;
}

RollingResult validate_rolling(double angle_deg, double steps_per_contact) {
  const double theta = angle_deg * std::numbers::pi / 180.0;
  RollingResult r;
  r.angle_deg = angle_deg;
  r.a_theory = 5.0 / 7.0 * gravity_acceleration * std::sin(theta);
  dem::Scene s = impact_scene(0.5, 0.5, 0.5, steps_per_contact);
  // The incline is the plane z = 0 with gravity tilted by theta: down-slope is +x.
  s.gravity = {gravity_acceleration * std::sin(theta), 0.0, -gravity_acceleration * std::cos(theta)};
  s.planes = {{{0, 0, 0}, {0, 0, 1}, {}}};
  const double m = glass_density * std::numbers::pi / 6.0 * std::pow(bead_diameter, 3);
  dem::DerivedParameters d;
  {
    dem::Scene probe = s;
    probe.particles = {{{0, 0, 0.5 * bead_diameter}, {}, {}, bead_diameter}};
    dem::build_simulation(probe, 1, &d);
  }
  const double resting_overlap = m * gravity_acceleration * std::cos(theta) / d.contact.k_n;
  s.particles = {{{0, 0, 0.5 * bead_diameter - resting_overlap}, {}, {}, bead_diameter}};
  auto sim = dem::build_simulation(s, 1, &d);
  // Let the tangential spring's start-up oscillation decay (e_t = 0.5 halves it per contact time).
  const double settle = 40.0 * d.contact_time, measure = 0.05;
  sim->advance(std::llround(settle / d.time_step));
  const double v1 = sim->particles().vx[0], t1 = sim->time();
  sim->advance(std::llround(measure / d.time_step));
  const auto& p = sim->particles();
  r.a_measured = (p.vx[0] - v1) / (sim->time() - t1);
  r.slip_velocity = std::abs(p.vx[0] - 0.5 * bead_diameter * p.wy[0]);
  return r;
}

EnergyResult validate_energy(long long steps, std::size_t particles, double steps_per_contact, unsigned threads) {
  // A dense bed of 1 mm beads in a closed box under gravity. First it is poured and settled with
  // strong damping (e_n = 0.3, mu = 0.5); then the settled bed is given small random velocities
  // and run elastic (e_n = e_t = 1) and frictionless (mu = 0), so its total energy (kinetic,
  // potential above the floor, stored in the springs) must be conserved.
  constexpr double pour_speed = 0.05, agitation = 0.01;  // m/s per component
  constexpr double settle_time = 0.05;                    // s: the pour lands and comes to rest
  const auto side_count = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(particles) / 10.0)));
  const double side = static_cast<double>(side_count) * bead_diameter;
  const double layers = std::ceil(static_cast<double>(particles) / static_cast<double>(side_count * side_count));
  const double spacing = 1.02 * bead_diameter;
  const double height = 1.3 * layers * spacing * static_cast<double>(side_count) / std::floor(side / spacing);
  dem::Scene settle = impact_scene(0.3, 0.3, 0.5, steps_per_contact);
  settle.gravity = {0.0, 0.0, -gravity_acceleration};
  settle.box = dem::BoxSpec{{0, 0, 0}, {side, side, height}, false, {}, false};
  settle.fill = dem::FillSpec{particles, bead_diameter, 0.0, 2.0, {0, 0, 0}, {side, side, height}, {spacing, spacing, spacing}, 0.5, pour_speed, 7};
  dem::DerivedParameters d;
  auto bed = dem::build_simulation(settle, threads, &d);
  bed->advance(std::llround(settle_time / d.time_step));

  dem::Scene s = settle;
  s.fill.reset();
  s.material.e_n = s.material.e_t = 1.0;
  s.material.mu = 0.0;
  s.material.k_n = d.contact.k_n;
  auto stream = realisation_stream(7, 1);
  const auto& settled = bed->particles();
  for (const std::size_t i : dem::id_order(settled)) {
    const Vec3 v{agitation * standard_normal(stream), agitation * standard_normal(stream), agitation * standard_normal(stream)};
    s.particles.push_back({settled.position(i), v, {}, 2.0 * settled.radius[i]});
  }
  auto sim = dem::build_simulation(s, threads, &d);
  EnergyResult r;
  r.contacts_settled = bed->state().contacts;
  r.steps = steps;
  r.particles = particles;
  sim->advance(0);
  const dem::EnergyBudget start = sim->energy();
  const double e0 = start.balance();
  const double fluctuating0 = start.kinetic_translational + start.kinetic_rotational + start.stored;
  constexpr int samples = 100;
  for (int k = 1; k <= samples; ++k) {
    sim->advance(steps / samples + (k <= steps % samples ? 1 : 0));
    const double change = std::abs(sim->energy().balance() - e0);
    r.relative_drift = std::max(r.relative_drift, change / e0);
    r.drift_of_kinetic = std::max(r.drift_of_kinetic, change / fluctuating0);
    r.final_relative_change = change / e0;
  }
  r.contacts_at_end = sim->state().contacts;
  r.time_step = d.time_step;
  return r;
}

ChladniGravityResult validate_chladni_gravity(const ChladniGravityOptions& o) {
  chladni::PlateMode mode;  // 2 x 2 mode, 0.62 m, 50 Hz, Gamma = 0.91 (thesis Fig. 6.5)
  const auto starts = chladni::grid_start_points(mode, o.grid, true);
  ChladniGravityResult r;

  dem::Scene s;
  s.name = "chladni-gravity";
  s.t_end = o.t_end;
  s.particle_contacts = false;
  s.steps_per_contact = o.steps_per_contact;
  s.material.impact_speed = o.impact_speed;
  s.plate = dem::PlateSpec{mode.Lx, mode.Ly, mode.k, mode.l, mode.f, mode.gamma, 0.0, 0.0, false, 1e-3, "steel"};
  const double m = s.material.density * std::numbers::pi / 6.0 * std::pow(bead_diameter, 3);
  for (const auto& p : starts) s.particles.push_back({{p.x, p.y, 0.5 * bead_diameter}, {}, {}, bead_diameter});
  dem::DerivedParameters d;
  auto sim = dem::build_simulation(s, o.threads, &d);
  // Start each bead at rest in its static equilibrium overlap, so no bounce is started.
  {
    dem::Scene rest = s;
    const double overlap = m * gravity_acceleration / d.contact.k_n;
    for (auto& p : rest.particles) p.position.z -= overlap;
    sim = dem::build_simulation(rest, o.threads, &d);
  }
  r.k_n = d.contact.k_n;
  r.time_step = d.time_step;
  const auto t0 = std::chrono::steady_clock::now();
  r.steps = std::llround(o.t_end / d.time_step);
  sim->advance(r.steps);
  r.dem_time_s = seconds_since(t0);
  r.max_overlap_fraction = sim->state().max_overlap_fraction;

  const auto t1 = std::chrono::steady_clock::now();
  chladni::PredictOptions po;
  po.t_end = o.t_end;
  po.threads = o.threads;
  if (o.full_theory) po.method = chladni::PredictMethod::full;
  const auto prediction = chladni::predict_positions(mode, starts, po);
  r.theory_time_s = seconds_since(t1);

  const auto& p = sim->particles();
  double sum2 = 0.0, sum_disp = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto k = static_cast<std::size_t>(p.id[i]);
    const auto& th = prediction.positions[k];
    r.points.push_back({starts[k].x, starts[k].y, p.x[i], p.y[i], th.x, th.y});
  }
  std::sort(r.points.begin(), r.points.end(), [](const auto& a, const auto& b) { return a.y0 != b.y0 ? a.y0 < b.y0 : a.x0 < b.x0; });
  for (const auto& q : r.points) {
    const double e = std::hypot(q.x_dem - q.x_theory, q.y_dem - q.y_theory);
    sum2 += e * e;
    r.max_error_m = std::max(r.max_error_m, e);
    sum_disp += std::hypot(q.x_theory - q.x0, q.y_theory - q.y0);
  }
  r.rms_error_m = std::sqrt(sum2 / static_cast<double>(r.points.size()));
  r.mean_displacement_m = sum_disp / static_cast<double>(r.points.size());
  return r;
}

}  // namespace nvs::validation
