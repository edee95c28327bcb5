#include "dem_reference/simulation.hpp"

#include "common/error.hpp"
#include "dem_reference/contact_batch.hpp"

#include <algorithm>
#include <cmath>

namespace nvs::dem {

// One thread's contacts of the block it is working on (reused from block to block): the walls and
// the listed pairs within reach of each particle, in the order found.
struct Simulation::ContactScratch {
  ContactBatch walls, pairs;
  PairGeometry geometry;
  std::vector<std::uint32_t> wall_surface, pair_index;  // which surface; which listed pair
  std::vector<Vec3> wall_velocity;                      // of the surface at the contact
  std::vector<std::uint32_t> wall_end, pair_end;        // per particle: one past its last contact

  void clear() {
    walls.clear();
    pairs.clear();
    geometry.clear();
    wall_surface.clear();
    pair_index.clear();
    wall_velocity.clear();
    wall_end.clear();
    pair_end.clear();
  }
};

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
  placement_.resize(n);
  motion_.resize(n);
  tallies_.resize((n + particles_per_block - 1) / particles_per_block);
  team_ = std::make_unique<WorkerTeam>(std::max(1u, settings_.threads));
  for (std::size_t k = 0; k < team_->size(); ++k) scratch_.push_back(std::make_unique<ContactScratch>());
  scatter_ = team_->size() == 1;
  reaction_force_.assign(n, Vec3{});
  reaction_torque_.assign(n, Vec3{});
  if (plate_) plate_secant_ = std::sqrt(1.0 + std::pow(plate_->steepest_slope(), 2));
  if (settings_.particle_contacts) {
    rebuild_neighbours();
  } else {
    sync_contact_flags();
  }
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
  permute_packed(placement_, order);
  permute_packed(motion_, order);
  const std::size_t s = surface_count();
  aligned_vector<Vec3> wall_stretch(state_.wall_stretch.size());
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

template <class T>
void Simulation::permute_packed(aligned_vector<T>& values, const std::vector<std::uint32_t>& order) {
  aligned_vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = values[order[k]];
  values.swap(out);
}

void Simulation::pack(std::size_t i, const Vec3& v_step, const Vec3& w_step) {
  const Particles& p = state_.particles;
  placement_[i] = {p.x[i], p.y[i], p.z[i], p.radius[i]};
  motion_[i] = {v_step, w_step, p.velocity(i), p.angular_velocity(i)};
}

void Simulation::split_blocks() {
  // Contiguous runs of blocks of about equal work, one per thread: a thread then mostly reads
  // neighbours it wrote itself, instead of taking them from the other core's cache (interleaved
  // blocks ran two threads at the speed of one, measured). A block's work is counted as its
  // particles, a quarter of its listed pairs (a distance test each) and four times the contacts it
  // had at the last step (the contact law); the weights only move work between threads, never
  // change a result.
  constexpr double pair_weight = 0.25, contact_weight = 4.0;
  const NeighbourList& nl = state_.neighbours;
  const std::size_t blocks = tallies_.size(), threads = team_->size();
  auto work = [&](std::size_t b) {
    const std::size_t first = b * particles_per_block, last = block_end(b);
    const double pairs = nl.row_start.size() > last ? nl.row_start[last] - nl.row_start[first] : 0.0;
    return static_cast<double>(last - first) + pair_weight * pairs + contact_weight * static_cast<double>(tallies_[b].contacts);
  };
  double total = 0.0;
  for (std::size_t b = 0; b < blocks; ++b) total += work(b);
  segments_.assign(1, 0);
  double done = 0.0;
  for (std::size_t b = 0; b < blocks && segments_.size() < threads; ++b) {
    done += work(b);
    if (done >= total * static_cast<double>(segments_.size()) / static_cast<double>(threads)) segments_.push_back(b + 1);
  }
  while (segments_.size() <= threads) segments_.push_back(blocks);
}

void Simulation::sync_contact_flags() {
  const std::size_t pairs = state_.neighbours.pair_count();
  pair_force_.assign(pairs, PairForce{});
  auto nonzero = [](const Vec3& v) { return v.x != 0.0 || v.y != 0.0 || v.z != 0.0; };
  pair_active_.resize(pairs);
  pair_sqrt_m_eff_.resize(pairs);
  pair_inv_diameter_.resize(pairs);
  const Particles& p = state_.particles;
  const NeighbourList& nl = state_.neighbours;
  for (std::size_t i = 0; i + 1 < nl.row_start.size(); ++i) {
    for (std::uint32_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
      const double mi = p.mass[i], mj = p.mass[nl.partner[q]];
      pair_sqrt_m_eff_[q] = std::sqrt(mi * mj / (mi + mj));
      pair_inv_diameter_[q] = 0.5 / std::min(p.radius[i], p.radius[nl.partner[q]]);
    }
  }
  for (std::size_t q = 0; q < pairs; ++q) pair_active_[q] = nonzero(state_.neighbours.stretch[q]) ? 1 : 0;
  const std::size_t n = state_.particles.size(), s = surface_count();
  sqrt_mass_.resize(n);
  for (std::size_t i = 0; i < n; ++i) sqrt_mass_[i] = std::sqrt(p.mass[i]);
  wall_active_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t w = 0; w < s; ++w) {
      if (nonzero(state_.wall_stretch[i * s + w])) wall_active_[i] |= 1u << w;
    }
  }
  split_blocks();
}

// The forces of one block in three passes: find the contacts that can act (scalar: a distance or
// plane test each), evaluate them lane by lane (contact_batch.hpp), and add them up per particle in
// the order found (walls, then pairs by partner).
void Simulation::forces_on_block(std::size_t block, double spring_dt, ContactScratch& scratch) {
  BlockTally tally;
  const std::size_t end = block_end(block);
  for (std::size_t first = block * particles_per_block; first < end; first += particles_per_batch) {
    forces_on_particles(first, std::min(end, first + particles_per_batch), spring_dt, scratch, tally);
  }
  tally.max_displacement2 = tallies_[block].max_displacement2;
  tally.speed_bound = tallies_[block].speed_bound;
  tallies_[block] = tally;
}

void Simulation::forces_on_particles(std::size_t first, std::size_t last, double spring_dt, ContactScratch& scratch,
                                     BlockTally& tally) {
  Particles& p = state_.particles;
  NeighbourList& nl = state_.neighbours;
  const double t = state_.time;
  const std::size_t s = surface_count();
  scratch.clear();
  // A contact can act in this step only if its gap is below half a step's travel (contact_window):
  // with no particle faster than speed_bound_ (L1 norm), a pair's gap must be below dt speed_bound_.
  const double pair_reach = spring_dt * speed_bound_;
  for (std::size_t i = first; i < last; ++i) {
    const Placement& pi = placement_[i];
    const Motion& ki = motion_[i];
    const Vec3 xi{pi.x, pi.y, pi.z};
    const double ri = pi.r;
    std::uint32_t& touching = wall_active_[i];
    auto untouch = [&](std::size_t w) {
      const std::uint32_t bit = 1u << w;
      if (touching & bit) state_.wall_stretch[i * s + w] = {};
      touching &= ~bit;
    };
    auto add_surface = [&](std::size_t w, const Vec3& inward, double overlap, const Vec3& surface_velocity) {
      const auto [c, k] = scratch.walls.append();
      const Vec3 n = -inward, arm = ri * n;
      const Vec3 vc = ki.v_step + cross(ki.w_step, arm) - surface_velocity;
      const Vec3 vh = ki.v_half + cross(ki.w_half, arm) - surface_velocity;
      const Vec3& stretch = state_.wall_stretch[i * s + w];
      c.nx[k] = n.x; c.ny[k] = n.y; c.nz[k] = n.z; c.overlap[k] = overlap;
      c.vx[k] = vc.x; c.vy[k] = vc.y; c.vz[k] = vc.z;
      c.hx[k] = vh.x; c.hy[k] = vh.y; c.hz[k] = vh.z;
      c.sqrt_m_eff[k] = sqrt_mass_[i];
      c.inv_diameter[k] = 0.5 / ri;
      c.sx[k] = stretch.x; c.sy[k] = stretch.y; c.sz[k] = stretch.z;
      scratch.wall_surface.push_back(static_cast<std::uint32_t>(w));
      scratch.wall_velocity.push_back(surface_velocity);
    };
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const SurfaceNow& wall = walls_now_[w];
      const double overlap = ri - dot(xi - wall.point, wall.inward);
      if (overlap <= -0.5 * spring_dt * (speed_bound_ + wall.speed_bound)) {
        untouch(w);
      } else {
        add_surface(w, wall.inward, overlap, wall.velocity);
      }
    }
    if (plate_) {
      // A bead this high cannot touch in this step: its gap along the local normal,
      // (z - z_s) cos(theta), exceeds R plus half a step's travel wherever it is. The test only saves
      // the plate's evaluation; it never changes a force.
      const double reach = 0.5 * spring_dt * (speed_bound_ + std::abs(plate_->amplitude * plate_->omega));
      if (!plate_->covers(xi.x, xi.y) || xi.z - plate_->highest() >= (ri + reach) * plate_secant_) {
        untouch(walls_.size());
      } else {
        const SurfacePoint sp = plate_->at(xi.x, xi.y, t);
        const double cos_theta = 1.0 / std::sqrt(1.0 + sp.slope_x * sp.slope_x + sp.slope_y * sp.slope_y);
        const Vec3 inward{-sp.slope_x * cos_theta, -sp.slope_y * cos_theta, cos_theta};
        add_surface(walls_.size(), inward, ri - (xi.z - sp.height) * cos_theta, {0.0, 0.0, sp.vertical_velocity});
      }
    }
    scratch.wall_end.push_back(static_cast<std::uint32_t>(scratch.walls.size()));

    if (settings_.particle_contacts) {
      for (std::uint32_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
        const std::uint32_t j = nl.partner[q];
        const Placement& pj = placement_[j];
        const double dx = pj.x - xi.x, dy = pj.y - xi.y, dz = pj.z - xi.z;
        const double rsum = ri + pj.r;
        const double dist2 = dx * dx + dy * dy + dz * dz, reach = rsum + pair_reach;
        if (dist2 >= reach * reach) {
          if (pair_active_[q]) nl.stretch[q] = {};
          pair_active_[q] = 0;
          continue;
        }
        const Motion& kj = motion_[j];
        const auto [g, k] = scratch.geometry.append();
        const auto [c, kc] = scratch.pairs.append();
        g.dx[k] = dx; g.dy[k] = dy; g.dz[k] = dz; g.radius_sum[k] = rsum;
        const Vec3 dv = ki.v_step - kj.v_step, rw = ri * ki.w_step + pj.r * kj.w_step;
        const Vec3 dh = ki.v_half - kj.v_half, rh = ri * ki.w_half + pj.r * kj.w_half;
        g.dvx[k] = dv.x; g.dvy[k] = dv.y; g.dvz[k] = dv.z; g.rwx[k] = rw.x; g.rwy[k] = rw.y; g.rwz[k] = rw.z;
        g.dhx[k] = dh.x; g.dhy[k] = dh.y; g.dhz[k] = dh.z; g.rhx[k] = rh.x; g.rhy[k] = rh.y; g.rhz[k] = rh.z;
        c.sqrt_m_eff[kc] = pair_sqrt_m_eff_[q];
        c.inv_diameter[kc] = pair_inv_diameter_[q];
        c.sx[kc] = nl.stretch[q].x; c.sy[kc] = nl.stretch[q].y; c.sz[kc] = nl.stretch[q].z;
        scratch.pair_index.push_back(q);
      }
    }
    scratch.pair_end.push_back(static_cast<std::uint32_t>(scratch.pairs.size()));
  }

  pair_kinematics(scratch.geometry, scratch.pairs);
  const ContactTally on_walls = evaluate_contacts(law_, scratch.walls, spring_dt);
  const ContactTally on_pairs = evaluate_contacts(law_, scratch.pairs, spring_dt);

  tally.dissipated += spring_dt * (on_walls.dissipated_power + on_pairs.dissipated_power);
  tally.stored += on_walls.stored_energy + on_pairs.stored_energy;
  tally.max_overlap = std::max({tally.max_overlap, on_walls.max_overlap_fraction, on_pairs.max_overlap_fraction});
  tally.contacts += on_walls.contacts + on_pairs.contacts;
  const Vec3 g = effective_gravity(t);
  const Vec3 frame_force_per_mass = g - settings_.gravity;
  std::size_t wall_k = 0, pair_k = 0;
  for (std::size_t i = first; i < last; ++i) {
    const double ri = placement_[i].r, mi = p.mass[i];
    Vec3 f = mi * g, torque{};
    tally.boundary_work += spring_dt * dot(mi * frame_force_per_mass, motion_[i].v_step);
    for (const std::size_t end = scratch.wall_end[i - first]; wall_k < end; ++wall_k) {
      const auto [cw, l] = scratch.walls.at(wall_k);
      const std::size_t w = scratch.wall_surface[wall_k];
      const std::uint32_t bit = 1u << w;
      state_.wall_stretch[i * s + w] = {cw.sx[l], cw.sy[l], cw.sz[l]};
      if (cw.overlap[l] > 0.0) {
        wall_active_[i] |= bit;
      } else {
        wall_active_[i] &= ~bit;
      }
      if (cw.weight[l] == 0.0) continue;
      const Vec3 force{cw.fx[l], cw.fy[l], cw.fz[l]};
      f += force;
      torque += ri * Vec3{cw.ax[l], cw.ay[l], cw.az[l]};
      tally.boundary_work += spring_dt * dot(force, scratch.wall_velocity[wall_k]);
    }
    for (const std::size_t end = scratch.pair_end[i - first]; pair_k < end; ++pair_k) {
      const auto [cp, l] = scratch.pairs.at(pair_k);
      const std::uint32_t q = scratch.pair_index[pair_k];
      nl.stretch[q] = {cp.sx[l], cp.sy[l], cp.sz[l]};
      if (cp.weight[l] == 0.0) {
        pair_active_[q] = 0;
        continue;
      }
      pair_active_[q] = cp.overlap[l] > 0.0 ? 1 : 2;  // 2: force only, no spring
      const Vec3 force{cp.fx[l], cp.fy[l], cp.fz[l]};
      const Vec3 arm{cp.ax[l], cp.ay[l], cp.az[l]};
      f += force;
      torque += ri * arm;
      if (scatter_) {
        const std::uint32_t j = nl.partner[q];
        reaction_force_[j] -= force;
        reaction_torque_[j] += placement_[j].r * arm;
      } else {
        pair_force_[q] = {force, arm};
      }
    }
    p.fx[i] = f.x; p.fy[i] = f.y; p.fz[i] = f.z;
    p.tx[i] = torque.x; p.ty[i] = torque.y; p.tz[i] = torque.z;
  }
}

void Simulation::gather_and_kick_block(std::size_t block, bool gather) {
  Particles& p = state_.particles;
  const NeighbourList& nl = state_.neighbours;
  const double half_dt = 0.5 * settings_.time_step;
  for (std::size_t j = block * particles_per_block; j < block_end(block); ++j) {
    if (gather) {
      // The reactions of the pairs in which j is second, summed in increasing order of the first
      // particle (the order the single-thread scatter adds them in), then j's own forces.
      Vec3 f, t;
      if (scatter_) {
        f = reaction_force_[j];
        t = reaction_torque_[j];
        reaction_force_[j] = reaction_torque_[j] = Vec3{};
      } else {
        const double rj = p.radius[j];
        for (std::uint32_t k = nl.column_start[j]; k < nl.column_start[j + 1]; ++k) {
          const std::uint32_t q = nl.column_pair[k];
          if (!pair_active_[q]) continue;
          const PairForce& pf = pair_force_[q];
          f -= pf.force;
          t += rj * pf.arm;
        }
      }
      p.fx[j] = f.x + p.fx[j]; p.fy[j] = f.y + p.fy[j]; p.fz[j] = f.z + p.fz[j];
      p.tx[j] = t.x + p.tx[j]; p.ty[j] = t.y + p.ty[j]; p.tz[j] = t.z + p.tz[j];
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
    const Vec3 v_step{p.vx[i] + a * p.fx[i], p.vy[i] + a * p.fy[i], p.vz[i] + a * p.fz[i]};
    pack(i, v_step, {p.wx[i] + b * p.tx[i], p.wy[i] + b * p.ty[i], p.wz[i] + b * p.tz[i]});
    speed = std::max(speed, std::abs(v_step.x) + std::abs(v_step.y) + std::abs(v_step.z));
    const double dx = p.x[i] - state_.reference_x[i], dy = p.y[i] - state_.reference_y[i],
                 dz = p.z[i] - state_.reference_z[i];
    max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
  }
  tallies_[block].max_displacement2 = max_d2;
  tallies_[block].speed_bound = speed;
}

void Simulation::compute_forces(double spring_dt) {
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
  for_each_block([&](std::size_t b, std::size_t thread) { forces_on_block(b, spring_dt, *scratch_[thread]); });
  for_each_block([&](std::size_t b) { gather_and_kick_block(b, settings_.particle_contacts); });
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
    for (std::size_t i = 0; i < p.size(); ++i) pack(i, p.velocity(i), p.angular_velocity(i));
    for (std::size_t b = 0; b < tallies_.size(); ++b) {
      for (std::size_t i = b * particles_per_block; i < block_end(b); ++i) {
        tallies_[b].speed_bound = std::max(tallies_[b].speed_bound, std::abs(p.vx[i]) + std::abs(p.vy[i]) + std::abs(p.vz[i]));
      }
    }
    compute_forces(0.0);
    state_.forces_ready = true;
  }
  const double half_skin2 = 0.25 * settings_.skin * settings_.skin;
  for (long long k = 0; k < steps; ++k) {
    for_each_block([&](std::size_t b) { kick_drift_block(b); });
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
