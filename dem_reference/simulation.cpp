#include "dem_reference/simulation.hpp"

#include "common/error.hpp"
#include "dem_reference/contact_window.hpp"

#include <algorithm>
#include <cmath>

namespace nvs::dem {

Simulation::Simulation(Particles particles, std::vector<PlaneWall> walls, std::optional<FlexiblePlate> plate,
                       const ContactMaterial& material, const EngineSettings& settings)
    : walls_(std::move(walls)), plate_(std::move(plate)), law_(spring_dashpot_law(material)), settings_(settings) {
  state_.particles = std::move(particles);
  const std::size_t n = state_.particles.size();
  if (surface_count() > 32) {
    throw InputError("the scene has " + std::to_string(surface_count()) + " walls and plates; at most 32 are supported");
  }
  state_.wall_stretch.assign(n * surface_count(), Vec3{});
  wall_active_.assign(n, 0);
  state_.reference_x = state_.particles.x;
  state_.reference_y = state_.particles.y;
  state_.reference_z = state_.particles.z;
  state_.neighbours.row_start.assign(n + 1, 0);
  state_.neighbours.column_start.assign(n + 1, 0);
  for (auto* v : {&vx_, &vy_, &vz_, &wx_, &wy_, &wz_}) v->assign(n, 0.0);
  tallies_.resize((n + particles_per_block - 1) / particles_per_block);
  team_ = std::make_unique<WorkerTeam>(std::max(1u, settings_.threads));
  if (settings_.particle_contacts) rebuild_neighbours();
}

Simulation::~Simulation() = default;

void Simulation::restore(EngineState state) {
  if (state.particles.size() != state_.particles.size() || state.wall_stretch.size() != state_.wall_stretch.size()) {
    throw InputError("checkpoint holds " + std::to_string(state.particles.size()) + " particles and " +
                     std::to_string(state.wall_stretch.size()) + " wall contacts; the scene has " +
                     std::to_string(state_.particles.size()) + " and " + std::to_string(state_.wall_stretch.size()));
  }
  state_ = std::move(state);
  sync_contact_flags();
}

std::size_t Simulation::block_end(std::size_t block) const {
  return std::min(state_.particles.size(), (block + 1) * particles_per_block);
}

Vec3 Simulation::effective_gravity(double t) const {
  if (!settings_.frame_motion) return settings_.gravity;
  return settings_.gravity - settings_.frame_motion->acceleration(t);
}

void Simulation::rebuild_neighbours() {
  Particles& p = state_.particles;
  // Reorder by cell: the history moves with the particles it belongs to.
  const auto order = NeighbourList::spatial_order(p, pair_cutoff(p, settings_.skin));
  std::vector<std::uint32_t> new_index(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = static_cast<std::uint32_t>(k);
  auto history = state_.neighbours.active_history();
  for (auto& h : history) {
    std::uint32_t a = new_index[h.i], b = new_index[h.j];
    if (a > b) {
      std::swap(a, b);
      h.stretch = -h.stretch;
    }
    h.i = a;
    h.j = b;
  }
  p.permute(order);
  for (auto* v : {&vx_, &vy_, &vz_, &wx_, &wy_, &wz_}) {
    if (v->size() != order.size()) continue;
    std::vector<double> out(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = (*v)[order[k]];
    v->swap(out);
  }
  const std::size_t s = surface_count();
  std::vector<Vec3> wall_stretch(state_.wall_stretch.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    for (std::size_t w = 0; w < s; ++w) wall_stretch[k * s + w] = state_.wall_stretch[order[k] * s + w];
  }
  state_.wall_stretch.swap(wall_stretch);
  state_.neighbours.build(p, settings_.skin, std::move(history));
  state_.reference_x = p.x;
  state_.reference_y = p.y;
  state_.reference_z = p.z;
  ++state_.neighbour_builds;
  sync_contact_flags();
}

void Simulation::sync_contact_flags() {
  const std::size_t pairs = state_.neighbours.pair_count();
  for (auto* a : {&pair_fx_, &pair_fy_, &pair_fz_, &pair_cx_, &pair_cy_, &pair_cz_}) a->assign(pairs, 0.0);
  auto nonzero = [](const Vec3& v) { return v.x != 0.0 || v.y != 0.0 || v.z != 0.0; };
  pair_active_.resize(pairs);
  pair_sqrt_m_eff_.resize(pairs);
  const Particles& p = state_.particles;
  const NeighbourList& nl = state_.neighbours;
  for (std::size_t i = 0; i + 1 < nl.row_start.size(); ++i) {
    for (std::uint32_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
      const double mi = p.mass[i], mj = p.mass[nl.partner[q]];
      pair_sqrt_m_eff_[q] = std::sqrt(mi * mj / (mi + mj));
    }
  }
  for (std::size_t q = 0; q < pairs; ++q) pair_active_[q] = nonzero(state_.neighbours.stretch[q]) ? 1 : 0;
  const std::size_t n = state_.particles.size(), s = surface_count();
  wall_active_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t w = 0; w < s; ++w) {
      if (nonzero(state_.wall_stretch[i * s + w])) wall_active_[i] |= 1u << w;
    }
  }
}

void Simulation::forces_on_block(std::size_t block, double spring_dt) {
  Particles& p = state_.particles;
  NeighbourList& nl = state_.neighbours;
  BlockTally tally;
  const double t = state_.time;
  const Vec3 g = effective_gravity(t);
  const Vec3 frame_force_per_mass = g - settings_.gravity;
  const std::size_t s = surface_count();
  // A contact can act in this step only if its gap is below half a step's travel (contact_window):
  // with no particle faster than speed_bound_ (L1 norm), a pair's gap must be below dt speed_bound_.
  const double pair_reach = spring_dt * speed_bound_;
  for (std::size_t i = block * particles_per_block; i < block_end(block); ++i) {
    const Vec3 xi = p.position(i), vi{vx_[i], vy_[i], vz_[i]}, wi{wx_[i], wy_[i], wz_[i]};
    const double ri = p.radius[i], mi = p.mass[i];
    Vec3 f = mi * g, torque{};
    tally.boundary_work += spring_dt * dot(mi * frame_force_per_mass, vi);
    std::uint32_t& touching = wall_active_[i];

    auto touch_surface = [&](std::size_t w, const Vec3& inward, double overlap, const Vec3& surface_velocity) {
      const std::uint32_t bit = 1u << w;
      Vec3& stretch = state_.wall_stretch[i * s + w];
      const Vec3 n = -inward;
      const Vec3 vc = vi + cross(wi, ri * n) - surface_velocity;
      const double v_n = dot(vc, n);
      const ContactWindow window = spring_dt > 0.0 ? contact_window(overlap, v_n, spring_dt)
                                                   : ContactWindow{std::max(overlap, 0.0), overlap > 0.0 ? 1.0 : 0.0};
      const double sqrt_mi = std::sqrt(mi);
      if (overlap <= 0.0) {
        if (touching & bit) stretch = {};
        touching &= ~bit;
        if (!window.touching()) return;
        const ContactForce cf = law_.opening_or_closing({n, overlap, vc, vc, sqrt_mi, window.elastic_overlap, window.dashpot_weight});
        f += cf.force;
        tally.dissipated += spring_dt * cf.dissipated_power;
        tally.boundary_work += spring_dt * dot(cf.force, surface_velocity);
        return;
      }
      touching |= bit;
      const Vec3 vc_half = p.velocity(i) + cross(p.angular_velocity(i), ri * n) - surface_velocity;
      const ContactKinematics c{n, overlap, vc, vc_half, sqrt_mi, window.elastic_overlap, window.dashpot_weight};
      const ContactForce cf = law_.evaluate(c, stretch, spring_dt);
      f += cf.force;
      torque += ri * cross(n, cf.tangential);
      tally.dissipated += spring_dt * cf.dissipated_power;
      tally.boundary_work += spring_dt * dot(cf.force, surface_velocity);
      tally.stored += cf.stored_energy;
      tally.max_overlap = std::max(tally.max_overlap, overlap / (2.0 * ri));
      ++tally.contacts;
    };
    auto untouch = [&](std::size_t w) {
      const std::uint32_t bit = 1u << w;
      if (touching & bit) state_.wall_stretch[i * s + w] = {};
      touching &= ~bit;
    };
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const SurfaceNow& wall = walls_now_[w];
      const double overlap = ri - dot(xi - wall.point, wall.inward);
      if (overlap <= -0.5 * spring_dt * (speed_bound_ + wall.speed_bound)) {
        untouch(w);
        continue;
      }
      touch_surface(w, wall.inward, overlap, wall.velocity);
    }
    if (plate_) {
      // The plate is nowhere above z0 + a (its self-weight bending sags).
      const double highest = plate_->z0 + std::abs(plate_->amplitude);
      const double reach = 0.5 * spring_dt * (speed_bound_ + std::abs(plate_->amplitude * plate_->omega));
      if (!plate_->covers(xi.x, xi.y) || xi.z - ri - highest >= reach) {
        untouch(walls_.size());
      } else {
        const SurfacePoint sp = plate_->at(xi.x, xi.y, t);
        const double cos_theta = 1.0 / std::sqrt(1.0 + sp.slope_x * sp.slope_x + sp.slope_y * sp.slope_y);
        const Vec3 inward{-sp.slope_x * cos_theta, -sp.slope_y * cos_theta, cos_theta};
        touch_surface(walls_.size(), inward, ri - (xi.z - sp.height) * cos_theta, {0.0, 0.0, sp.vertical_velocity});
      }
    }

    if (settings_.particle_contacts) {
      for (std::uint32_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
        const std::uint32_t j = nl.partner[q];
        const double dx = p.x[j] - xi.x, dy = p.y[j] - xi.y, dz = p.z[j] - xi.z;
        const double rj = p.radius[j], rsum = ri + rj;
        const double dist2 = dx * dx + dy * dy + dz * dz, reach = rsum + pair_reach;
        std::uint8_t& active = pair_active_[q];
        if (dist2 >= reach * reach) {
          if (active) nl.stretch[q] = {};
          active = 0;
          continue;
        }
        const Vec3 d{dx, dy, dz};
        const double dist = std::sqrt(dist2);
        const Vec3 n = (1.0 / dist) * d;
        const Vec3 vc = vi - Vec3{vx_[j], vy_[j], vz_[j]} + cross(ri * wi + rj * Vec3{wx_[j], wy_[j], wz_[j]}, n);
        const double overlap = rsum - dist;
        const ContactWindow window = spring_dt > 0.0 ? contact_window(overlap, dot(vc, n), spring_dt)
                                                     : ContactWindow{std::max(overlap, 0.0), overlap > 0.0 ? 1.0 : 0.0};
        if (overlap <= 0.0) {
          if (active) nl.stretch[q] = {};
          active = 0;
          if (!window.touching()) continue;
          const ContactForce cf =
              law_.opening_or_closing({n, overlap, vc, vc, pair_sqrt_m_eff_[q], window.elastic_overlap, window.dashpot_weight});
          f += cf.force;
          pair_fx_[q] = cf.force.x; pair_fy_[q] = cf.force.y; pair_fz_[q] = cf.force.z;
          pair_cx_[q] = pair_cy_[q] = pair_cz_[q] = 0.0;
          active = 2;  // force only, no spring
          tally.dissipated += spring_dt * cf.dissipated_power;
          continue;
        }
        const Vec3 vc_half = p.velocity(i) - p.velocity(j) + cross(ri * p.angular_velocity(i) + rj * p.angular_velocity(j), n);
        const ContactKinematics c{n, overlap, vc, vc_half, pair_sqrt_m_eff_[q], window.elastic_overlap, window.dashpot_weight};
        const ContactForce cf = law_.evaluate(c, nl.stretch[q], spring_dt);
        const Vec3 arm = cross(n, cf.tangential);
        f += cf.force;
        torque += ri * arm;
        pair_fx_[q] = cf.force.x; pair_fy_[q] = cf.force.y; pair_fz_[q] = cf.force.z;
        pair_cx_[q] = arm.x; pair_cy_[q] = arm.y; pair_cz_[q] = arm.z;
        active = 1;
        tally.dissipated += spring_dt * cf.dissipated_power;
        tally.stored += cf.stored_energy;
        tally.max_overlap = std::max(tally.max_overlap, overlap / (2.0 * std::min(ri, rj)));
        ++tally.contacts;
      }
    }
    p.fx[i] = f.x; p.fy[i] = f.y; p.fz[i] = f.z;
    p.tx[i] = torque.x; p.ty[i] = torque.y; p.tz[i] = torque.z;
  }
  tally.max_displacement2 = tallies_[block].max_displacement2;
  tally.speed_bound = tallies_[block].speed_bound;
  tallies_[block] = tally;
}

void Simulation::gather_and_kick_block(std::size_t block, bool gather) {
  Particles& p = state_.particles;
  const NeighbourList& nl = state_.neighbours;
  const double half_dt = 0.5 * settings_.time_step;
  for (std::size_t j = block * particles_per_block; j < block_end(block); ++j) {
    if (gather) {
      double fx = p.fx[j], fy = p.fy[j], fz = p.fz[j], tx = p.tx[j], ty = p.ty[j], tz = p.tz[j];
      const double rj = p.radius[j];
      for (std::uint32_t k = nl.column_start[j]; k < nl.column_start[j + 1]; ++k) {
        const std::uint32_t q = nl.column_pair[k];
        if (!pair_active_[q]) continue;
        fx -= pair_fx_[q]; fy -= pair_fy_[q]; fz -= pair_fz_[q];
        tx += rj * pair_cx_[q]; ty += rj * pair_cy_[q]; tz += rj * pair_cz_[q];
      }
      p.fx[j] = fx; p.fy[j] = fy; p.fz[j] = fz;
      p.tx[j] = tx; p.ty[j] = ty; p.tz[j] = tz;
    }
    if (half_dt > 0.0 && state_.forces_ready) {
      const double a = half_dt * p.inv_mass[j], b = half_dt * p.inv_inertia[j];
      p.vx[j] += a * p.fx[j]; p.vy[j] += a * p.fy[j]; p.vz[j] += a * p.fz[j];
      p.wx[j] += b * p.tx[j]; p.wy[j] += b * p.ty[j]; p.wz[j] += b * p.tz[j];
    }
  }
}

void Simulation::kick_drift_block(std::size_t block) {
  Particles& p = state_.particles;
  const double dt = settings_.time_step, half_dt = 0.5 * dt;
  double max_d2 = 0.0, speed = 0.0;
  for (std::size_t i = block * particles_per_block; i < block_end(block); ++i) {
    const double a = half_dt * p.inv_mass[i], b = half_dt * p.inv_inertia[i];
    p.vx[i] += a * p.fx[i]; p.vy[i] += a * p.fy[i]; p.vz[i] += a * p.fz[i];
    p.wx[i] += b * p.tx[i]; p.wy[i] += b * p.ty[i]; p.wz[i] += b * p.tz[i];
    p.x[i] += dt * p.vx[i]; p.y[i] += dt * p.vy[i]; p.z[i] += dt * p.vz[i];
    vx_[i] = p.vx[i] + a * p.fx[i]; vy_[i] = p.vy[i] + a * p.fy[i]; vz_[i] = p.vz[i] + a * p.fz[i];
    wx_[i] = p.wx[i] + b * p.tx[i]; wy_[i] = p.wy[i] + b * p.ty[i]; wz_[i] = p.wz[i] + b * p.tz[i];
    speed = std::max(speed, std::abs(vx_[i]) + std::abs(vy_[i]) + std::abs(vz_[i]));
    const double dx = p.x[i] - state_.reference_x[i], dy = p.y[i] - state_.reference_y[i],
                 dz = p.z[i] - state_.reference_z[i];
    max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
  }
  tallies_[block].max_displacement2 = max_d2;
  tallies_[block].speed_bound = speed;
}

void Simulation::compute_forces(double spring_dt) {
  const std::size_t blocks = tallies_.size();
  const double t = state_.time;
  walls_now_.clear();
  for (const PlaneWall& w : walls_) {
    const bool fixed = settings_.frame_motion.has_value();
    const Vec3 v = fixed ? Vec3{} : w.motion.velocity(t);
    walls_now_.push_back({fixed ? w.point : w.point + w.motion.displacement(t), w.normal, v,
                          std::abs(v.x) + std::abs(v.y) + std::abs(v.z)});
  }
  speed_bound_ = 0.0;
  for (const auto& tally : tallies_) speed_bound_ = std::max(speed_bound_, tally.speed_bound);
  team_->for_each_block(blocks, [&](std::size_t b) { forces_on_block(b, spring_dt); });
  team_->for_each_block(blocks, [&](std::size_t b) { gather_and_kick_block(b, settings_.particle_contacts); });
  double max_overlap = 0.0, stored = 0.0;
  long long contacts = 0;
  for (const auto& tally : tallies_) {
    state_.dissipated += tally.dissipated;
    state_.boundary_work += tally.boundary_work;
    stored += tally.stored;
    contacts += tally.contacts;
    max_overlap = std::max(max_overlap, tally.max_overlap);
  }
  state_.stored = stored;
  state_.contacts = contacts;
  state_.last_max_overlap_fraction = max_overlap;
  state_.max_overlap_fraction = std::max(state_.max_overlap_fraction, max_overlap);
}

void Simulation::advance(long long steps) {
  if (!state_.forces_ready) {
    const Particles& p = state_.particles;
    vx_ = p.vx; vy_ = p.vy; vz_ = p.vz; wx_ = p.wx; wy_ = p.wy; wz_ = p.wz;
    for (std::size_t b = 0; b < tallies_.size(); ++b) {
      for (std::size_t i = b * particles_per_block; i < block_end(b); ++i) {
        tallies_[b].speed_bound = std::max(tallies_[b].speed_bound, std::abs(p.vx[i]) + std::abs(p.vy[i]) + std::abs(p.vz[i]));
      }
    }
    compute_forces(0.0);
    state_.forces_ready = true;
  }
  const std::size_t blocks = tallies_.size();
  const double half_skin2 = 0.25 * settings_.skin * settings_.skin;
  for (long long k = 0; k < steps; ++k) {
    team_->for_each_block(blocks, [&](std::size_t b) { kick_drift_block(b); });
    ++state_.steps;
    state_.time = static_cast<double>(state_.steps) * settings_.time_step;
    if (settings_.particle_contacts) {
      double max_d2 = 0.0;
      for (const auto& t : tallies_) max_d2 = std::max(max_d2, t.max_displacement2);
      if (max_d2 > half_skin2) rebuild_neighbours();
    }
    compute_forces(settings_.time_step);
  }
}

EnergyBudget Simulation::energy() const {
  const Particles& p = state_.particles;
  EnergyBudget e;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.kinetic_translational += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    e.kinetic_rotational += 0.5 / p.inv_inertia[i] * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
    e.potential -= p.mass[i] * dot(settings_.gravity, p.position(i));
  }
  e.stored = state_.stored;
  e.dissipated = state_.dissipated;
  e.boundary_work = state_.boundary_work;
  return e;
}

}  // namespace nvs::dem
