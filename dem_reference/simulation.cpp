#include "dem_reference/simulation.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"
#include "dem_reference/contact_batch.hpp"
#include "dem_reference/rows_avx512.hpp"  // NVS_DEM_AVX512_ROWS

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>

namespace nvs::dem {

// One thread's contacts of the block it is working on (reused from block to block): the walls and
// the listed pairs within reach of each particle, in the order found.
struct Simulation::ContactScratch {
  ContactBatch walls, pairs;
  std::vector<std::uint32_t> wall_surface, pair_index;  // which surface; which listed pair
  std::vector<Vec3> wall_velocity;                      // of the surface at the contact
  std::vector<std::uint32_t> wall_end, pair_end;        // per particle: one past its last contact
  // The block's own forces and torques (walls, pairs as first particle, gravity), per particle of
  // the block: read back by finish_block while they are still in the cache.
  std::array<Vec3, particles_per_block> force, torque;

  // Room in the index arrays for a batch of `particles` with at most `wall_contacts` and
  // `pair_contacts` contacts (the lanes are reserved by their batches).
  void reserve(std::size_t particles, std::size_t wall_contacts, std::size_t pair_contacts) {
    grow(wall_surface, wall_contacts);
    grow(wall_velocity, wall_contacts);
    grow(pair_index, pair_contacts);
    grow(wall_end, particles);
    grow(pair_end, particles);
  }
  template <class V>
  static void grow(V& v, std::size_t n) {
    if (v.size() < n) v.resize(n);
  }
};

Simulation::Simulation(Particles particles, std::vector<PlaneWall> walls, std::optional<FlexiblePlate> plate,
                       const ContactMaterial& material, const EngineSettings& settings)
    : walls_(std::move(walls)), plate_(std::move(plate)), law_(spring_dashpot_law(material)), settings_(settings),
      schedule_(std::max(1u, settings.threads)) {
  state_.particles = std::move(particles);
  const std::size_t n = state_.particles.size();
  if (surface_count() > 32) {
    throw InputError("the scene has " + std::to_string(surface_count()) + " walls and plates; at most 32 are supported");
  }
  state_.wall_stretch.assign(n * surface_count(), Vec3{});
  state_.reference_x = state_.particles.x;
  state_.reference_y = state_.particles.y;
  state_.reference_z = state_.particles.z;
  state_.neighbours.row_start.assign(n + 1, 0);
  state_.neighbours.column_start.assign(n + 1, 0);
  size_particle_arrays();
  team_ = std::make_unique<WorkerTeam>(std::max(1u, settings_.threads));
  for (std::size_t k = 0; k < team_->size(); ++k) scratch_.push_back(std::make_unique<ContactScratch>());
  takeovers_.resize(team_->size());
  removes_departed_ = plate_.has_value() && walls_.empty();
  if (plate_) plate_secant_ = std::sqrt(1.0 + std::pow(plate_->steepest_slope(), 2));
  state_.skin = settings_.skin;
  if (settings_.particle_contacts) {
    rebuild_neighbours();
  } else {
    sync_contact_flags();
  }
}

Simulation::~Simulation() = default;

void Simulation::set_force_field(std::unique_ptr<ParticleForceField> field) {
  field_ = std::move(field);
  field_->share_threads(team_.get());
  removes_departed_ = false;
  state_.field_force.resize(state_.particles.size());
}

void Simulation::update_field(bool advance) {
  const std::size_t n = state_.particles.size();
  ParticleSnapshot& snap = field_snapshot_;
  snap.position.resize(n);
  snap.velocity.resize(n);
  snap.radius.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Placement& at = packed_[i].at;
    snap.position[i] = {at.x, at.y, at.z};
    snap.velocity[i] = packed_[i].motion.v_step;
    snap.radius[i] = at.r;
  }
  field_->update(snap, state_.time, effective_gravity(state_.time), advance, state_.field_force);
}

void Simulation::restore(EngineState state) {
  const std::size_t n = state.particles.size();
  if (n > state_.particles.size() || state.wall_stretch.size() != n * surface_count()) {
    throw InputError("holds " + std::to_string(n) + " particles and " + std::to_string(state.wall_stretch.size()) +
                     " wall contacts; the scene has " + std::to_string(state_.particles.size()) + " particles and " +
                     std::to_string(surface_count()) + " surfaces");
  }
  state_ = std::move(state);
  if (field_ && state_.field_force.size() != n) {
    // A checkpoint without the field (a bed settled in vacuum): the field starts from its own
    // initial state, its forces computed afresh at the first step.
    state_.field_force.assign(n, Vec3{});
    state_.forces_ready = false;
  }
  size_particle_arrays();
  walls_scanned_since_build_ = false;
  sync_contact_flags();
}

void Simulation::size_particle_arrays() {
  const Particles& p = state_.particles;
  const std::size_t n = p.size(), blocks = (n + particles_per_block - 1) / particles_per_block;
  packed_.resize(n);
  relative_speed_.resize(n);
  reaction_force_.assign(n, Vec3{});
  reaction_torque_.assign(n, Vec3{});
  shared_force_.assign(blocks * particles_per_block, Vec3{});
  shared_torque_.assign(blocks * particles_per_block, Vec3{});
  wall_active_.assign(n, 0);
  wall_candidates_.assign(n, 0);
  scan_x_ = p.x;
  scan_y_ = p.y;
  scan_z_ = p.z;
  if (tallies_.size() == blocks) return;
  // The bounds of the last drift hold for any subset of its particles: every block keeps them all.
  BlockTally bounds;
  for (const auto& t : tallies_) {
    bounds.max_move2 = std::max(bounds.max_move2, t.max_move2);
    bounds.displacements.add(t.displacements);
    bounds.speed_bound = std::max(bounds.speed_bound, t.speed_bound);
    bounds.relative_speed_bound = std::max(bounds.relative_speed_bound, t.relative_speed_bound);
    bounds.spin_bound = std::max(bounds.spin_bound, t.spin_bound);
  }
  tallies_.assign(blocks, bounds);
}

bool Simulation::find_departed(std::vector<std::uint8_t>& departed) const {
  const Particles& p = state_.particles;
  const NeighbourList& nl = state_.neighbours;
  const FlexiblePlate& plate = *plate_;
  departed.assign(p.size(), 0);
  bool any = false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Placement& x = packed_[i].at;
    const Vec3& v = packed_[i].motion.v_half;
    const bool away = (x.x < 0.0 && v.x <= 0.0) || (x.x > plate.Lx && v.x >= 0.0) || (x.y < 0.0 && v.y <= 0.0) ||
                      (x.y > plate.Ly && v.y >= 0.0);
    if (!away || wall_active_[i] != 0) continue;
    bool touching = false;
    if (settings_.particle_contacts) {
      for (std::uint32_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) touching = touching || pair_active_[q] != 0;
      for (std::uint32_t k = nl.column_start[i]; k < nl.column_start[i + 1]; ++k) {
        touching = touching || pair_active_[nl.column_pair[k]] != 0;
      }
    }
    if (touching) continue;
    departed[i] = 1;
    any = true;
  }
  return any;
}

void Simulation::account_departed(const std::vector<std::uint8_t>& departed) {
  const Particles& p = state_.particles;
  const Vec3 g = effective_gravity(state_.time);
  const double half_dt = 0.5 * settings_.time_step;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!departed[i]) continue;
    const Vec3 v = p.velocity(i) + half_dt * g, w = p.angular_velocity(i);
    state_.removed_energy += 0.5 * p.mass[i] * dot(v, v) + 0.5 / p.inv_inertia[i] * dot(w, w) -
                             p.mass[i] * dot(settings_.gravity, p.position(i));
    ++state_.removed_particles;
  }
}

void Simulation::remove_departed(const std::vector<std::uint8_t>& departed) {
  sync_particles();
  account_departed(departed);
  std::vector<std::uint32_t> order;
  for (std::size_t i = 0; i < departed.size(); ++i) {
    if (!departed[i]) order.push_back(static_cast<std::uint32_t>(i));
  }
  keep_particles(order);
  state_.reference_x = state_.particles.x;
  state_.reference_y = state_.particles.y;
  state_.reference_z = state_.particles.z;
  state_.neighbours.row_start.assign(order.size() + 1, 0);
  state_.neighbours.column_start.assign(order.size() + 1, 0);
  sync_contact_flags();
}

void Simulation::keep_particles(const std::vector<std::uint32_t>& order) {
  permute_rows(state_.wall_stretch, order, surface_count(), wall_stretch_spare_);
  state_.particles.permute(order);
  permute_rows(packed_, order, 1, packed_spare_);
  permute_rows(relative_speed_, order, 1, relative_speed_spare_);
  if (!state_.field_force.empty()) {
    field_force_spare_.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) field_force_spare_[k] = state_.field_force[order[k]];
    state_.field_force.swap(field_force_spare_);
  }
  size_particle_arrays();
}

std::size_t Simulation::block_end(std::size_t block) const {
  return std::min(state_.particles.size(), (block + 1) * particles_per_block);
}

Vec3 Simulation::effective_gravity(double t) const {
  if (!settings_.frame_motion) return settings_.gravity;
  return settings_.gravity - settings_.frame_motion->acceleration(t);
}

bool Simulation::list_expired() const {
  // A pair left out of the list had a gap of at least the skin at the build. Since then every
  // particle has moved by the displacement box's centre D plus at most h (its half diagonal), so the
  // gap is at least skin - 2h now; the pair can act in this step only within a step's reach
  // (dt min(max |v|_1, max |v - V|_1), as in forces_on_particles). Any D will do: a bed that moves
  // as a whole keeps its list.
  DisplacementBox moved;
  double speed = 0.0, relative_speed = 0.0;
  for (const auto& t : tallies_) {
    moved.add(t.displacements);
    speed = std::max(speed, t.speed_bound);
    relative_speed = std::max(relative_speed, t.relative_speed_bound);
  }
  const double reach = (1.0 + 1e-9) * settings_.time_step * std::min(speed, relative_speed);
  return 2.0 * moved.half_diagonal() + reach >= state_.skin;
}

double Simulation::next_skin() const {
  // Per particle and step a list of skin s costs c_pair (L_0 + rho s) in pair tests, rho the pairs
  // per unit of gap beyond contact, and c_build / n(s) in builds, with n(s) = n_last s / s_last
  // steps between builds (the particles keep spreading at the pace they did). The least cost is at
  // s^2 = (c_build / c_pair) s_last / (rho n_last). rho is read from the last list's outer half
  // shell (the pairs a wider skin would add), c_build / c_pair was measured on the Faraday box
  // (its commit says how); the step from one list to the next is at most a factor of 2 each way.
  constexpr double rebuild_cost_in_pair_tests = 40.0;
  constexpr double thinnest_skin_fraction = 0.1;
  const double last = state_.skin;
  if (!settings_.adaptive_skin || state_.neighbour_builds == 0 || last <= 0.0) return settings_.skin;
  const double lasted = static_cast<double>(std::max(1LL, state_.steps - state_.list_built_step));
  const double rho = static_cast<double>(state_.neighbours.outer_shell_pairs) /
                     (static_cast<double>(state_.particles.size()) * 0.5 * last);
  double skin = rho > 0.0 ? std::sqrt(rebuild_cost_in_pair_tests * last / (rho * lasted)) : settings_.skin;
  skin = std::clamp(skin, 0.5 * last, 2.0 * last);
  return std::clamp(skin, thinnest_skin_fraction * settings_.skin, settings_.skin);
}

void Simulation::rebuild_neighbours(const std::vector<std::uint8_t>* departed) {
  sync_particles();
  require_finite_state();
  Particles& p = state_.particles;
  const double skin = next_skin();
  // Reorder by cell (cells of the largest skin, whatever this list's): the history moves with the
  // particles it belongs to. A departed particle touches nothing, so no history is its.
  auto order = NeighbourList::spatial_order(p, pair_cutoff(p, settings_.skin));
  if (departed) {
    account_departed(*departed);
    std::erase_if(order, [&](std::uint32_t k) { return (*departed)[k] != 0; });
  }
  std::vector<std::uint32_t> new_index(p.size());
  for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = static_cast<std::uint32_t>(k);
  auto history = state_.neighbours.active_history();
  if (departed) std::erase_if(history, [&](const auto& h) { return (*departed)[h.i] || (*departed)[h.j]; });
  for (auto& h : history) {
    std::uint32_t a = new_index[h.i], b = new_index[h.j];
    if (a > b) {
      std::swap(a, b);
      h.stretch = -h.stretch;
    }
    h.i = a;
    h.j = b;
  }
  keep_particles(order);
  state_.neighbours.build(p, skin, std::move(history), team_.get());
  state_.skin = skin;
  state_.list_built_step = state_.steps;
  state_.reference_x = p.x;
  state_.reference_y = p.y;
  state_.reference_z = p.z;
  ++state_.neighbour_builds;
  walls_scanned_since_build_ = false;
  sync_contact_flags();
}

template <class T>
void Simulation::permute_rows(aligned_vector<T>& values, const std::vector<std::uint32_t>& order, std::size_t width,
                              aligned_vector<T>& spare) {
  spare.resize(order.size() * width);
  for (std::size_t k = 0; k < order.size(); ++k) {
    for (std::size_t c = 0; c < width; ++c) spare[k * width + c] = values[order[k] * width + c];
  }
  values.swap(spare);
}

// The start of a run (kick_drift packs every later step).
void Simulation::pack(std::size_t i, const Vec3& v_step, const Vec3& w_step) {
  const Particles& p = state_.particles;
  packed_[i] = {{p.x[i], p.y[i], p.z[i], p.radius[i]}, {v_step, w_step, p.velocity(i), p.angular_velocity(i)}};
  const Vec3 u = v_step - reference_velocity_;
  relative_speed_[i] = std::abs(u.x) + std::abs(u.y) + std::abs(u.z);
}

double Simulation::block_work(std::size_t block) const {
  // A block's work is counted as its particles, a quarter of its listed pairs (a distance test
  // each) and four times the contacts it had at the last step (the contact law).
  constexpr double pair_weight = 0.25, contact_weight = 4.0;
  const NeighbourList& nl = state_.neighbours;
  const std::size_t first = block * particles_per_block, last = block_end(block);
  const double pairs = nl.row_start.size() > last ? nl.row_start[last] - nl.row_start[first] : 0.0;
  return static_cast<double>(last - first) + pair_weight * pairs + contact_weight * static_cast<double>(tallies_[block].contacts);
}

void Simulation::split_blocks() {
  std::vector<double> work(tallies_.size());
  for (std::size_t b = 0; b < work.size(); ++b) work[b] = block_work(b);
  schedule_.split(work, settings_.uneven_runs);
  mark_shared_blocks();
}

void Simulation::mark_shared_blocks() {
  // A particle whose lowest first partner (the first of its column) lies in an earlier thread's run
  // of blocks receives forces from two threads.
  const std::size_t n = state_.particles.size();
  std::vector<std::size_t> segment_of(tallies_.size());
  for (std::size_t t = 0; t < schedule_.runs(); ++t) {
    for (std::size_t b = schedule_.first_block(t); b < schedule_.end_block(t); ++b) segment_of[b] = t;
  }
  gathers_reactions_.assign(n, 0);
  block_shared_.assign(tallies_.size(), 0);
  if (!settings_.particle_contacts) return;
  for (std::size_t j = 0; j < n; ++j) {
    if (first_partner_[j] == no_partner) continue;
    if (segment_of[first_partner_[j] / particles_per_block] < segment_of[j / particles_per_block]) {
      gathers_reactions_[j] = 1;
      block_shared_[j / particles_per_block] = 1;
    }
  }
}

void Simulation::sync_contact_flags() {
  // Per pair and per particle, in chunks of rows on all threads: each chunk writes only its own
  // rows' pairs and particles, and first_partner_ of the particles whose first listed pair is in
  // its rows (one writer each).
  const Particles& p = state_.particles;
  const NeighbourList& nl = state_.neighbours;
  const std::size_t n = p.size(), s = surface_count(), pairs = nl.pair_count();
  pair_force_.resize(pairs);
  pair_active_.resize(pairs);
  pair_sqrt_m_eff_.resize(pairs);
  pair_inv_diameter_.resize(pairs);
  sqrt_mass_.resize(n);
  wall_active_.resize(n);
  first_partner_.assign(n, no_partner);
  const bool listed = nl.row_start.size() == n + 1;  // a scene without particle contacts has no list
  const std::size_t chunks = team_->size() > 1 ? chunks_per_thread * team_->size() : 1;
  auto nonzero = [](const Vec3& v) { return v.x != 0.0 || v.y != 0.0 || v.z != 0.0; };
  team_->for_each_block(chunks, [&](std::size_t c) {
    const std::size_t first = n * c / chunks, last = n * (c + 1) / chunks;
    for (std::size_t i = first; i < last; ++i) {
      const std::uint32_t row_end = listed ? nl.row_start[i + 1] : 0;
      for (std::uint32_t q = listed ? nl.row_start[i] : 0; q < row_end; ++q) {
        const std::uint32_t j = nl.partner[q];
        const double mi = p.mass[i], mj = p.mass[j];
        pair_sqrt_m_eff_[q] = std::sqrt(mi * mj / (mi + mj));
        pair_inv_diameter_[q] = 0.5 / std::min(p.radius[i], p.radius[j]);
        pair_active_[q] = nonzero(nl.stretch[q]) ? 1 : 0;
        pair_force_[q] = PairForce{};
        if (nl.column_pair[nl.column_start[j]] == q) first_partner_[j] = static_cast<std::uint32_t>(i);
      }
      sqrt_mass_[i] = std::sqrt(p.mass[i]);
      std::uint32_t touching = 0;
      for (std::size_t w = 0; w < s; ++w) {
        if (nonzero(state_.wall_stretch[i * s + w])) touching |= 1u << w;
      }
      wall_active_[i] = touching;
    }
  });
  const std::size_t blocks = tallies_.size();
  block_first_partner_.assign(blocks, no_partner);
  block_reach_.assign(blocks, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t b = i / particles_per_block;
    block_first_partner_[b] = std::min(block_first_partner_[b], first_partner_[i]);
    if (listed && nl.row_start[i + 1] > nl.row_start[i]) block_reach_[b] = std::max(block_reach_[b], nl.partner[nl.row_start[i + 1] - 1]);
  }
  split_blocks();
}

// The forces of one block in three passes: find the contacts that can act (scalar: a distance or
// plane test each), evaluate them lane by lane (contact_batch.hpp), and add them up per particle in
// the order found (walls, then pairs by partner).
void Simulation::forces_on_block(std::size_t block, double spring_dt, std::size_t scatter_end, ContactScratch& scratch) {
  BlockTally tally;
  const std::size_t end = block_end(block);
  for (std::size_t first = block * particles_per_block; first < end; first += particles_per_batch) {
    forces_on_particles(first, std::min(end, first + particles_per_batch), spring_dt, scatter_end, scratch, tally);
  }
  tally.max_move2 = tallies_[block].max_move2;
  tally.displacements = tallies_[block].displacements;
  tally.speed_bound = tallies_[block].speed_bound;
  tally.relative_speed_bound = tallies_[block].relative_speed_bound;
  tally.spin_bound = tallies_[block].spin_bound;
  tally.velocity_sum = tallies_[block].velocity_sum;
  tallies_[block] = tally;
}

void Simulation::forces_on_particles(std::size_t first, std::size_t last, double spring_dt, std::size_t scatter_end,
                                     ContactScratch& scratch, BlockTally& tally) {
  Particles& p = state_.particles;
  NeighbourList& nl = state_.neighbours;
  const double t = state_.time;
  const std::size_t s = surface_count();
  // The arrays through local pointers: the pair flags are bytes, and a store through a byte may
  // alias anything, so with members the compiler reloaded every array's address after each flag.
  const Packed* const packed = packed_.data();
  const std::uint32_t* const row_start = nl.row_start.data();
  const std::uint32_t* const partner = nl.partner.data();
  Vec3* const pair_stretch = nl.stretch.data();
  std::uint8_t* const pair_active = pair_active_.data();
  const double* const pair_sqrt_m_eff = pair_sqrt_m_eff_.data();
  const double* const pair_inv_diameter = pair_inv_diameter_.data();
  Vec3* const wall_stretch = state_.wall_stretch.data();
  std::uint32_t* const wall_active = wall_active_.data();
  const std::size_t pairs_listed = settings_.particle_contacts ? row_start[last] - row_start[first] : 0;
  scratch.reserve(last - first, (last - first) * s, pairs_listed);
  ContactLane* const wall_lanes = scratch.walls.reserve((last - first) * s);
  ContactLane* const pair_lanes = scratch.pairs.reserve(pairs_listed);
  std::size_t walls_found = 0, pairs_found = 0;

  // A contact can act in this step only if its gap is below half a step's approach, 0.5 dt |v_n|
  // (contact_window), v_n the relative velocity along the normal (the spins add nothing along it):
  // each wall, the plate and each pair is tested with its own v_n, plus a margin far above the
  // rounding of the v_n the window computes, so a contact left out would have had no force. A
  // pair is tested after the cheaper bounds |v_n| <= |v_i - v_j|_1 <= dt min(speed_bound_,
  // relative_speed_bound_) (no particle is faster than speed_bound_ in the L1 norm, nor than
  // relative_speed_bound_ relative to the reference velocity) and <= 0.5 dt (u_i + u_j)
  // (u = relative_speed_). The bounds only spare work: with the same margins as the own-reach test
  // and more, a pair they leave out would fail that test too, so they never change a force (nor
  // does the reference velocity, which a restart starts afresh). In the flying Faraday bed most
  // particles lie a fraction of a micrometre from a side wall or a neighbour, moving along it:
  // the L1 norm let them all into the contact law, v_n does not (flight 1.15 to 1.27 times faster).
  constexpr double reach_margin = 1.0 + 1e-12;  // for the rounding of the window's own v_n
  constexpr double bound_margin = 1.0 + 1e-9;   // for the rounding of the bounds against |v_i - v_j|_1
  constexpr double rounding_share = 1e-10;      // of a speed or squared length: far above its rounding
  constexpr std::size_t wall_prefetch_distance = 8;
  // A particle's record is first read in a step as a listed partner, up to a few hundred places
  // before its own turn (the span of the neighbouring cells in the cell order), further ahead
  // than the hardware streams the records; its position line is fetched that far ahead (flight
  // 1.012, pressed bed 1.008 on one core; 32 and 96 places had given 1.008 and 1.005).
  constexpr std::size_t record_prefetch_distance = 256;
  const double pair_reach = spring_dt * bound_margin * std::min(speed_bound_, relative_speed_bound_);
  const double* const relative_speed = relative_speed_.data();
  const std::uint32_t all_walls = walls_.empty() ? 0u : ~0u >> (32 - walls_.size());
  // The wall springs of a particle a few places ahead are fetched early: the touching ones are
  // scattered (one particle in three, 144 bytes apart), so the hardware does not stream them, and
  // their load drew a tenth of the pressed bed's samples (perf; 1.03 times faster with it).
  const std::size_t prefetch_end = state_.particles.size();
  for (std::size_t i = first; i < last; ++i) {
    if (i + record_prefetch_distance < prefetch_end) __builtin_prefetch(&packed[i + record_prefetch_distance].at);
    if (i + wall_prefetch_distance < prefetch_end) {
      const std::size_t ahead = i + wall_prefetch_distance;
      for (std::uint32_t bits = wall_active[ahead]; bits != 0; bits &= bits - 1) {
        __builtin_prefetch(&wall_stretch[ahead * s + static_cast<std::size_t>(std::countr_zero(bits))]);
      }
    }
    const Placement& pi = packed[i].at;
    const Motion& ki = packed[i].motion;
    const Vec3 xi{pi.x, pi.y, pi.z};
    const double ri = pi.r;
    const double own_speed = std::abs(ki.v_step.x) + std::abs(ki.v_step.y) + std::abs(ki.v_step.z);
    const double own_relative_speed = relative_speed[i];
    const double own_spin = ri * (std::abs(ki.w_step.x) + std::abs(ki.w_step.y) + std::abs(ki.w_step.z));
    // A surface's contact acts only within half a step's approach along its normal: there the
    // spin adds nothing to v_n, only rounding (bounded with a wide margin).
    auto surface_out_of_reach = [&](double overlap, const Vec3& inward, const Vec3& surface_velocity, double surface_speed) {
      const double normal_speed = std::abs(dot(ki.v_step - surface_velocity, inward)) +
                                  rounding_share * (own_speed + surface_speed + own_spin);
      return overlap <= -0.5 * spring_dt * normal_speed * reach_margin;
    };
    std::uint32_t touching = wall_active[i];
    auto untouch = [&](std::size_t w) {
      const std::uint32_t bit = 1u << w;
      if (touching & bit) wall_stretch[i * s + w] = {};
      touching &= ~bit;
    };
    auto add_surface = [&](std::size_t w, const Vec3& inward, double overlap, const Vec3& surface_velocity) {
      ContactLane& c = wall_lanes[walls_found / lane_count];
      const std::size_t k = walls_found % lane_count;
      const Vec3 n = -inward, arm = ri * n;
      const Vec3 vc = ki.v_step + cross(ki.w_step, arm) - surface_velocity;
      const Vec3 vh = ki.v_half + cross(ki.w_half, arm) - surface_velocity;
      const Vec3& stretch = wall_stretch[i * s + w];
      c.nx[k] = n.x; c.ny[k] = n.y; c.nz[k] = n.z; c.overlap[k] = overlap;
      c.vx[k] = vc.x; c.vy[k] = vc.y; c.vz[k] = vc.z;
      c.hx[k] = vh.x; c.hy[k] = vh.y; c.hz[k] = vh.z;
      c.sqrt_m_eff[k] = sqrt_mass_[i];
      c.inv_diameter[k] = 0.5 / ri;
      c.sx[k] = stretch.x; c.sy[k] = stretch.y; c.sz[k] = stretch.z;
      scratch.wall_surface[walls_found] = static_cast<std::uint32_t>(w);
      scratch.wall_velocity[walls_found] = surface_velocity;
      ++walls_found;
    };
    std::uint32_t near = 0;
    for (std::uint32_t listed = scan_walls_ ? all_walls : wall_candidates_[i]; listed != 0; listed &= listed - 1) {
      const auto w = static_cast<std::size_t>(std::countr_zero(listed));
      const SurfaceNow& wall = walls_now_[w];
      const double overlap = ri - dot(xi - wall.point, wall.inward);
      if (overlap > -wall_scan_gap_) near |= 1u << w;
      if (surface_out_of_reach(overlap, wall.inward, wall.velocity, wall.speed_bound)) {
        untouch(w);
      } else {
        add_surface(w, wall.inward, overlap, wall.velocity);
      }
    }
    if (scan_walls_) wall_candidates_[i] = near;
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
        const double overlap = ri - (xi.z - sp.height) * cos_theta;
        const Vec3 surface_velocity{0.0, 0.0, sp.vertical_velocity};
        if (surface_out_of_reach(overlap, inward, surface_velocity, std::abs(sp.vertical_velocity))) {
          untouch(walls_.size());
        } else {
          add_surface(walls_.size(), inward, overlap, surface_velocity);
        }
      }
    }
    wall_active[i] = touching;
    scratch.wall_end[i - first] = static_cast<std::uint32_t>(walls_found);

    if (pairs_listed > 0) {
      for (std::uint32_t q = row_start[i]; q < row_start[i + 1]; ++q) {
        const std::uint32_t j = partner[q];
        const Placement& pj = packed[j].at;
        const double dx = pj.x - xi.x, dy = pj.y - xi.y, dz = pj.z - xi.z;
        const double rsum = ri + pj.r;
        const double dist2 = dx * dx + dy * dy + dz * dz, reach = rsum + pair_reach;
        auto out_of_reach = [&] {
          if (pair_active[q]) {
            pair_stretch[q] = {};
            pair_active[q] = 0;
          }
        };
        const Motion& kj = packed[j].motion;
        // A touching pair acts (every reach below is at least rsum); one that does not touch
        // acts only if it can close within half a step. In the pressed bed two listed pairs in
        // three touch, and skip the tests.
        if (dist2 >= rsum * rsum) {
          if (dist2 >= reach * reach * reach_margin) {
            out_of_reach();
            continue;
          }
          const double bound_reach = rsum + 0.5 * spring_dt * bound_margin * (own_relative_speed + relative_speed[j]);
          if (dist2 >= bound_reach * bound_reach * reach_margin) {
            out_of_reach();
            continue;
          }
          // The pair's own reach along its normal: it acts only if d - R < dt/2 |v_n|, with
          // v_n = (v_i - v_j) . (x_j - x_i) / d (the spins add nothing along the normal, only
          // rounding); times d + R <= 2 d that is d^2 - R^2 < dt |(v_i - v_j) . (x_j - x_i)|, no
          // square root needed. A bed in flight has most pairs a fraction of a micrometre apart
          // but hardly approaching (measured in the Faraday box: 0.86 pairs per particle within
          // the first reach, 0.02 touching).
          const Vec3 dv = ki.v_step - kj.v_step;
          const double dv_l1 = std::abs(dv.x) + std::abs(dv.y) + std::abs(dv.z);
          const double approach = std::abs(dv.x * dx + dv.y * dy + dv.z * dz) + rounding_share * reach * (dv_l1 + 2.0 * spin_bound_);
          if (dist2 - rsum * rsum >= spring_dt * approach * bound_margin + rounding_share * rsum * rsum) {
            out_of_reach();
            continue;
          }
        }
        ContactLane& c = pair_lanes[pairs_found / lane_count];
        const std::size_t k = pairs_found % lane_count;
        const double distance = std::sqrt(dist2);
        const Vec3 n = (1.0 / distance) * Vec3{dx, dy, dz};
        const Vec3 dv = ki.v_step - kj.v_step;
        const Vec3 rw = ri * ki.w_step + pj.r * kj.w_step;
        const Vec3 dh = ki.v_half - kj.v_half, rh = ri * ki.w_half + pj.r * kj.w_half;
        const Vec3 vc = dv + cross(rw, n), vh = dh + cross(rh, n);
        c.nx[k] = n.x; c.ny[k] = n.y; c.nz[k] = n.z; c.overlap[k] = rsum - distance;
        c.vx[k] = vc.x; c.vy[k] = vc.y; c.vz[k] = vc.z;
        c.hx[k] = vh.x; c.hy[k] = vh.y; c.hz[k] = vh.z;
        c.sqrt_m_eff[k] = pair_sqrt_m_eff[q];
        c.inv_diameter[k] = pair_inv_diameter[q];
        const Vec3& stretch = pair_stretch[q];
        c.sx[k] = stretch.x; c.sy[k] = stretch.y; c.sz[k] = stretch.z;
        scratch.pair_index[pairs_found] = q;
        ++pairs_found;
      }
    }
    scratch.pair_end[i - first] = static_cast<std::uint32_t>(pairs_found);
  }
  scratch.walls.resize(walls_found);
  scratch.pairs.resize(pairs_found);

  const ContactTally on_walls = evaluate_contacts(law_, scratch.walls, spring_dt);
  const ContactTally on_pairs = evaluate_contacts(law_, scratch.pairs, spring_dt);

  tally.dissipated += spring_dt * (on_walls.dissipated_power + on_pairs.dissipated_power);
  tally.stored += on_walls.stored_energy + on_pairs.stored_energy;
  tally.max_overlap = std::max({tally.max_overlap, on_walls.max_overlap_fraction, on_pairs.max_overlap_fraction});
  tally.contacts += on_walls.contacts + on_pairs.contacts;
  const Vec3 g = gravity_now_;
  const Vec3 frame_force_per_mass = g - settings_.gravity;
  const Vec3* const field_force = field_ ? state_.field_force.data() : nullptr;
  double boundary_work = 0.0, gas_work = 0.0;
  std::size_t wall_k = 0, pair_k = 0;
  // Local pointers, as above: the flags stored below are bytes.
  const double* const mass = p.mass.data();
  const std::uint32_t* const wall_surface = scratch.wall_surface.data();
  const Vec3* const wall_velocity = scratch.wall_velocity.data();
  const std::uint32_t* const wall_end = scratch.wall_end.data();
  const std::uint32_t* const pair_index = scratch.pair_index.data();
  const std::uint32_t* const pair_end = scratch.pair_end.data();
  const std::uint8_t* const gathers_reactions = gathers_reactions_.data();
  PairForce* const pair_force = pair_force_.data();
  Vec3* const reaction_force = reaction_force_.data();
  Vec3* const reaction_torque = reaction_torque_.data();
  Vec3* const own_force = scratch.force.data();
  Vec3* const own_torque = scratch.torque.data();
  for (std::size_t i = first; i < last; ++i) {
    const double ri = packed[i].at.r, mi = mass[i];
    // The body force (particle_force_field.hpp): gravity, the frame's inertial force, the field's.
    Vec3 f = mi * g, torque{};
    boundary_work += dot(mi * frame_force_per_mass, packed[i].motion.v_step);
    if (field_force) {
      f += field_force[i];
      gas_work += dot(field_force[i], packed[i].motion.v_step);
    }
    std::uint32_t touching = wall_active[i];
    for (const std::size_t end = wall_end[i - first]; wall_k < end; ++wall_k) {
      const ContactLane& cw = wall_lanes[wall_k / lane_count];
      const std::size_t l = wall_k % lane_count;
      const std::size_t w = wall_surface[wall_k];
      const std::uint32_t bit = 1u << w;
      wall_stretch[i * s + w] = {cw.sx[l], cw.sy[l], cw.sz[l]};
      touching = cw.overlap[l] > 0.0 ? touching | bit : touching & ~bit;
      if (cw.weight[l] == 0.0) continue;
      const Vec3 force{cw.fx[l], cw.fy[l], cw.fz[l]};
      f += force;
      torque += ri * Vec3{cw.ax[l], cw.ay[l], cw.az[l]};
      boundary_work += dot(force, wall_velocity[wall_k]);
    }
    wall_active[i] = touching;
    for (const std::size_t end = pair_end[i - first]; pair_k < end; ++pair_k) {
      const ContactLane& cp = pair_lanes[pair_k / lane_count];
      const std::size_t l = pair_k % lane_count;
      const std::uint32_t q = pair_index[pair_k];
      pair_stretch[q] = {cp.sx[l], cp.sy[l], cp.sz[l]};
      if (cp.weight[l] == 0.0) {
        pair_active[q] = 0;
        continue;
      }
      pair_active[q] = cp.overlap[l] > 0.0 ? 1 : 2;  // 2: force only, no spring
      const Vec3 force{cp.fx[l], cp.fy[l], cp.fz[l]};
      const Vec3 arm{cp.ax[l], cp.ay[l], cp.az[l]};
      f += force;
      torque += ri * arm;
      const std::uint32_t j = partner[q];
      if (j >= scatter_end || gathers_reactions[j]) {
        pair_force[q] = {force, arm};
      } else {
        // Fused, as in the gather (finish_block): both ways round alike whatever the compiler
        // contracts, so the sum is the same on any number of threads.
        reaction_force[j] -= force;
        reaction_torque[j] = mul_add(packed[j].at.r, arm, reaction_torque[j]);
      }
    }
    own_force[i % particles_per_block] = f;
    own_torque[i % particles_per_block] = torque;
  }
  tally.boundary_work += spring_dt * boundary_work;
  tally.gas_work += spring_dt * gas_work;
}

bool Simulation::has_vector_rows() {
#ifdef NVS_DEM_AVX512_ROWS
  return true;
#else
  return false;
#endif
}

void Simulation::gather_reactions(std::size_t j, Vec3& force, Vec3& torque) const {
  const NeighbourList& nl = state_.neighbours;
  const double rj = state_.particles.radius[j];
  force = torque = Vec3{};
  for (std::uint32_t k = nl.column_start[j]; k < nl.column_start[j + 1]; ++k) {
    const std::uint32_t q = nl.column_pair[k];
    if (!pair_active_[q]) continue;
    const PairForce& pf = pair_force_[q];
    force -= pf.force;
    torque = mul_add(rj, pf.arm, torque);
  }
}

void Simulation::finish_block(std::size_t block, bool drift_next, const Vec3* own_force, const Vec3* own_torque) {
  Particles& p = state_.particles;
  const double half_dt = 0.5 * settings_.time_step;
  const bool kick = half_dt > 0.0 && state_.forces_ready;
  DriftTally drifted;
  std::size_t j = block * particles_per_block;
#ifdef NVS_DEM_AVX512_ROWS
  if (drift_next && settings_.vector_rows) j = finish_rows(block, kick, own_force, own_torque, drifted);
#endif
  for (; j < block_end(block); ++j) {
    Vec3 f = own_force[j % particles_per_block], t = own_torque[j % particles_per_block];
    if (settings_.particle_contacts) {
      // The reactions of the pairs in which j is second, summed in increasing order of the first
      // particle, then j's own forces.
      Vec3 rf, rt;
      if (gathers_reactions_[j]) {
        gather_reactions(j, rf, rt);
      } else {
        rf = reaction_force_[j];
        rt = reaction_torque_[j];
        reaction_force_[j] = reaction_torque_[j] = Vec3{};
      }
      f = rf + f;
      t = rt + t;
    }
    Vec3 v = packed_[j].motion.v_half, w = packed_[j].motion.w_half;
    const double a = half_dt * p.inv_mass[j], b = half_dt * p.inv_inertia[j];
    if (kick) {
      v = mul_add(a, f, v);
      w = mul_add(b, t, w);
    }
    // In the same loop, while the particle is in registers.
    if (drift_next) {
      const Placement& x = packed_[j].at;
      kick_drift(j, a, b, f, t, {x.x, x.y, x.z}, v, w, drifted);
    } else {
      // The step's forces are kept for the first kick of the next call to advance.
      p.fx[j] = f.x; p.fy[j] = f.y; p.fz[j] = f.z;
      p.tx[j] = t.x; p.ty[j] = t.y; p.tz[j] = t.z;
      p.vx[j] = v.x; p.vy[j] = v.y; p.vz[j] = v.z;
      p.wx[j] = w.x; p.wy[j] = w.y; p.wz[j] = w.z;
    }
  }
  if (drift_next) record_drift(block, drifted);
}

// Inlined into finish_block and kick_drift_block: once per particle and step. The particle's
// values are passed in and stored once: through the arrays themselves the compiler must reload
// each after every store (they might overlap).
[[gnu::always_inline]] inline void Simulation::kick_drift(std::size_t i, double a, double b, const Vec3& f, const Vec3& t,
                                                          const Vec3& x_now, Vec3 v, Vec3 w, DriftTally& drifted) {
  const Particles& p = state_.particles;
  const double dt = settings_.time_step;
  v = mul_add(a, f, v);
  w = mul_add(b, t, w);
  const Vec3 x = mul_add(dt, v, x_now);
  const Vec3 v_step = mul_add(a, f, v), w_step = mul_add(b, t, w);
  packed_[i] = {{x.x, x.y, x.z, p.radius[i]}, {v_step, w_step, v, w}};
  const Vec3 u = v_step - reference_velocity_;
  const double relative_speed = std::abs(u.x) + std::abs(u.y) + std::abs(u.z);
  relative_speed_[i] = relative_speed;
  drifted.speed_bound = std::max(drifted.speed_bound, std::abs(v_step.x) + std::abs(v_step.y) + std::abs(v_step.z));
  drifted.relative_speed_bound = std::max(drifted.relative_speed_bound, relative_speed);
  drifted.spin_bound = std::max(drifted.spin_bound, p.radius[i] * (std::abs(w_step.x) + std::abs(w_step.y) + std::abs(w_step.z)));
  drifted.velocity_sum += v_step;
  drifted.displacements.add(x - Vec3{state_.reference_x[i], state_.reference_y[i], state_.reference_z[i]});
  const Vec3 m = x - Vec3{scan_x_[i], scan_y_[i], scan_z_[i]};
  drifted.max_move2 = std::max(drifted.max_move2, mul_add(m.z, m.z, mul_add(m.y, m.y, m.x * m.x)));
}

void Simulation::DisplacementBox::add(const Vec3& d) {
  low = {std::min(low.x, d.x), std::min(low.y, d.y), std::min(low.z, d.z)};
  high = {std::max(high.x, d.x), std::max(high.y, d.y), std::max(high.z, d.z)};
}

void Simulation::DisplacementBox::add(const DisplacementBox& b) {
  add(b.low);
  add(b.high);
}

double Simulation::DisplacementBox::half_diagonal() const {
  const Vec3 extent = high - low;
  return 0.5 * std::sqrt(dot(extent, extent));
}

void Simulation::record_drift(std::size_t block, const DriftTally& drifted) {
  tallies_[block].max_move2 = drifted.max_move2;
  tallies_[block].displacements = drifted.displacements;
  tallies_[block].speed_bound = drifted.speed_bound;
  tallies_[block].relative_speed_bound = drifted.relative_speed_bound;
  tallies_[block].spin_bound = drifted.spin_bound;
  tallies_[block].velocity_sum = drifted.velocity_sum;
}

void Simulation::kick_drift_block(std::size_t block) {
  const Particles& p = state_.particles;
  const double half_dt = 0.5 * settings_.time_step;
  DriftTally drifted;
  for (std::size_t i = block * particles_per_block; i < block_end(block); ++i) {
    kick_drift(i, half_dt * p.inv_mass[i], half_dt * p.inv_inertia[i], {p.fx[i], p.fy[i], p.fz[i]}, {p.tx[i], p.ty[i], p.tz[i]},
               p.position(i), p.velocity(i), p.angular_velocity(i), drifted);
  }
  record_drift(block, drifted);
}

void Simulation::choose_wall_scan(double spring_dt) {
  // A wall with gap g at the scan has a gap of at least g - (the particle's move since) - (the wall's
  // travel since) now, and acts only within half a step's travel (forces_on_particles); the lists
  // hold while that stays short. Their width is two of the largest skins, whatever the pair list's.
  const double skin = settings_.skin;
  double reach = 0.0;
  for (const SurfaceNow& w : walls_now_) reach = std::max(reach, 0.5 * spring_dt * (speed_bound_ + w.speed_bound));
  scan_walls_ = !settings_.particle_contacts || !walls_scanned_since_build_;
  for (std::size_t w = 0; w < walls_now_.size() && !scan_walls_; ++w) {
    const double travel = std::abs(dot(walls_now_[w].point - wall_scan_point_[w], walls_now_[w].inward));
    scan_walls_ = wall_scan_gap_ - (1.0 + 1e-9) * largest_move_ - travel <= reach;  // a margin for rounding
  }
  if (!scan_walls_) return;
  wall_scan_gap_ = 2.0 * skin + reach;
  if (settings_.particle_contacts) {
    for (std::size_t i = 0; i < packed_.size(); ++i) {
      scan_x_[i] = packed_[i].at.x;
      scan_y_[i] = packed_[i].at.y;
      scan_z_[i] = packed_[i].at.z;
    }
  }
  wall_scan_point_.clear();
  for (const SurfaceNow& w : walls_now_) wall_scan_point_.push_back(w.point);
  walls_scanned_since_build_ = true;
}

void Simulation::choose_reference_velocity() {
  // The mean of the velocities the last drift packed (summed in block order: the same on any
  // number of threads); zero when there are none yet. Any V gives a valid bound.
  Vec3 sum;
  for (const auto& tally : tallies_) sum += tally.velocity_sum;
  reference_velocity_ = state_.particles.size() > 0 ? (1.0 / static_cast<double>(state_.particles.size())) * sum : Vec3{};
}

void Simulation::force_block(std::size_t block, double spring_dt, std::size_t scatter_end, bool drift_next,
                             ContactScratch& scratch) {
  forces_on_block(block, spring_dt, scatter_end, scratch);
  if (!block_shared_[block]) {
    finish_block(block, drift_next, scratch.force.data(), scratch.torque.data());
  } else {
    const auto at = static_cast<std::ptrdiff_t>(block * particles_per_block);
    std::copy(scratch.force.begin(), scratch.force.end(), shared_force_.begin() + at);
    std::copy(scratch.torque.begin(), scratch.torque.end(), shared_torque_.begin() + at);
  }
}

double Simulation::force_run(std::size_t run, double spring_dt, bool drift_next) {
  ContactScratch& scratch = *scratch_[run];
  double work = 0.0;
  std::uint32_t block = 0, end = 0;
  while (schedule_.claim(run, block, end)) {
    force_block(block, spring_dt, std::min(state_.particles.size(), std::size_t{end} * particles_per_block), drift_next, scratch);
    work += block_work(block);
  }
  const std::size_t runs = schedule_.runs();
  for (std::size_t k = 1; k < runs; ++k) work += steal_blocks(run, (run + k) % runs, spring_dt, drift_next);
  return work;
}

double Simulation::steal_blocks(std::size_t thief, std::size_t victim, double spring_dt, bool drift_next) {
  // Beyond every partner of the blocks the victim has claimed (the one in hand included).
  const std::size_t victim_first = schedule_.first_block(victim);
  auto allowed = [&](std::uint32_t next) {
    std::uint32_t reach = 0;
    for (std::size_t b = victim_first; b < next; ++b) reach = std::max(reach, block_reach_[b]);
    return static_cast<std::uint32_t>(next > victim_first ? reach / particles_per_block + 1 : 0);
  };
  // The tests' uneven runs take from the earliest block allowed at every other step, where the
  // reach decides.
  const bool earliest = settings_.uneven_runs && state_.steps % 2 == 1;
  std::uint32_t first = 0, end = 0;
  if (!schedule_.take(victim, earliest, allowed, first, end)) return 0.0;
  // The taken particles with a partner before `first` gather their reactions, and their blocks wait.
  Takeover& taken = takeovers_[thief];
  const std::uint32_t from = first * static_cast<std::uint32_t>(particles_per_block);
  for (std::uint32_t b = first; b < end; ++b) {
    if (block_first_partner_[b] >= from) continue;
    for (std::size_t j = b * particles_per_block; j < block_end(b); ++j) {
      if (first_partner_[j] < from && !gathers_reactions_[j]) {
        gathers_reactions_[j] = 1;
        taken.gathering.push_back(static_cast<std::uint32_t>(j));
      }
    }
    if (!block_shared_[b]) {
      block_shared_[b] = 1;
      taken.shared.push_back(b);
    }
  }
  ++taken.count;
  ContactScratch& scratch = *scratch_[thief];
  const std::size_t scatter_end = std::min(state_.particles.size(), std::size_t{end} * particles_per_block);
  double work = 0.0;
  for (std::uint32_t b = first; b < end; ++b) {
    force_block(b, spring_dt, scatter_end, drift_next, scratch);
    work += block_work(b);
  }
  return work;
}

void Simulation::set_uneven_runs(bool on) {
  settings_.uneven_runs = on;
  split_blocks();
}

long long Simulation::steals() const {
  long long count = 0;
  for (const Takeover& taken : takeovers_) count += taken.count;
  return count;
}

void Simulation::compute_forces(double spring_dt, bool drift_next) {
  const double t = state_.time;
  gravity_now_ = effective_gravity(t);
  walls_now_.clear();
  for (const PlaneWall& w : walls_) {
    const bool fixed = settings_.frame_motion.has_value();
    const Vec3 v = fixed ? Vec3{} : w.motion.velocity(t);
    walls_now_.push_back({fixed ? w.point : w.point + w.motion.displacement(t), w.normal, v,
                          std::abs(v.x) + std::abs(v.y) + std::abs(v.z)});
  }
  speed_bound_ = relative_speed_bound_ = spin_bound_ = 0.0;
  double max_move2 = 0.0;
  for (const auto& tally : tallies_) {
    speed_bound_ = std::max(speed_bound_, tally.speed_bound);
    relative_speed_bound_ = std::max(relative_speed_bound_, tally.relative_speed_bound);
    spin_bound_ = std::max(spin_bound_, tally.spin_bound);
    max_move2 = std::max(max_move2, tally.max_move2);
  }
  largest_move_ = std::sqrt(max_move2);
  if (drift_next) choose_reference_velocity();
  choose_wall_scan(spring_dt);
  schedule_.open_claims();
  team_->for_each_block(schedule_.runs(), [&](std::size_t r) {
    const auto start = std::chrono::steady_clock::now();
    const double work = force_run(r, spring_dt, drift_next);
    schedule_.record(r, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), work);
  });
  bool any_shared = false;
  for (const std::uint8_t shared : block_shared_) any_shared = any_shared || shared;
  if (any_shared) {
    for_each_block([&](std::size_t b) {
      if (block_shared_[b]) {
        finish_block(b, drift_next, shared_force_.data() + b * particles_per_block, shared_torque_.data() + b * particles_per_block);
      }
    });
  }
  for (Takeover& taken : takeovers_) {
    for (const std::uint32_t j : taken.gathering) gathers_reactions_[j] = 0;
    for (const std::uint32_t b : taken.shared) block_shared_[b] = 0;
    taken.gathering.clear();
    taken.shared.clear();
  }
  double max_overlap = 0.0, stored = 0.0;
  long long contacts = 0;
  for (const auto& tally : tallies_) {
    state_.dissipated += tally.dissipated;
    state_.boundary_work += tally.boundary_work;
    state_.gas_work += tally.gas_work;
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
    reference_velocity_ = Vec3{};
    for (std::size_t i = 0; i < p.size(); ++i) pack(i, p.velocity(i), p.angular_velocity(i));
    for (std::size_t b = 0; b < tallies_.size(); ++b) {
      for (std::size_t i = b * particles_per_block; i < block_end(b); ++i) {
        tallies_[b].speed_bound = std::max(tallies_[b].speed_bound, std::abs(p.vx[i]) + std::abs(p.vy[i]) + std::abs(p.vz[i]));
        tallies_[b].relative_speed_bound = std::max(tallies_[b].relative_speed_bound, relative_speed_[i]);
        tallies_[b].spin_bound = std::max(tallies_[b].spin_bound, p.radius[i] * (std::abs(p.wx[i]) + std::abs(p.wy[i]) + std::abs(p.wz[i])));
      }
    }
    if (field_) update_field(false);
    compute_forces(0.0, false);
    state_.forces_ready = true;
  }
  if (steps <= 0) return;
  // Each step's force pass drifts into the next step, except the last: the state between calls
  // is at a whole step.
  choose_reference_velocity();
  for_each_block([&](std::size_t b) { kick_drift_block(b); });
  particles_behind_ = true;
  for (long long k = 0; k < steps; ++k) {
    ++state_.steps;
    state_.time = static_cast<double>(state_.steps) * settings_.time_step;
    if (removes_departed_ && find_departed(departed_)) {
      if (settings_.particle_contacts) {
        rebuild_neighbours(&departed_);
      } else {
        remove_departed(departed_);
      }
    } else if (settings_.particle_contacts && list_expired()) {
      rebuild_neighbours();
    }
    if (field_ && state_.steps % field_->steps_per_update() == 0) update_field(true);
    compute_forces(settings_.time_step, k + 1 < steps);
    particles_behind_ = true;
    if (team_->size() > 1 && schedule_.count_step()) split_blocks();
  }
  // The last step's kick wrote the velocities at the whole step; only the positions are behind.
  sync_particles(false);
}

void Simulation::sync_particles(bool velocities) {
  if (!particles_behind_) return;
  Particles& p = state_.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Placement& x = packed_[i].at;
    p.x[i] = x.x; p.y[i] = x.y; p.z[i] = x.z;
    if (!velocities) continue;
    const Motion& m = packed_[i].motion;
    p.vx[i] = m.v_half.x; p.vy[i] = m.v_half.y; p.vz[i] = m.v_half.z;
    p.wx[i] = m.w_half.x; p.wy[i] = m.w_half.y; p.wz[i] = m.w_half.z;
  }
  particles_behind_ = false;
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
  e.gas_work = state_.gas_work;
  e.removed = state_.removed_energy;
  return e;
}

void Simulation::require_finite_state() const {
  const Particles& p = state_.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool finite = std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.z[i]) &&
                        std::isfinite(p.vx[i]) && std::isfinite(p.vy[i]) && std::isfinite(p.vz[i]) &&
                        std::isfinite(p.wx[i]) && std::isfinite(p.wy[i]) && std::isfinite(p.wz[i]);
    if (finite) continue;
    throw SolverError("bead " + std::to_string(p.id[i]) + " at t = " + format_double(state_.time) +
                      " s: position (" + format_double(p.x[i]) + ", " + format_double(p.y[i]) + ", " +
                      format_double(p.z[i]) + ") m, velocity (" + format_double(p.vx[i]) + ", " +
                      format_double(p.vy[i]) + ", " + format_double(p.vz[i]) +
                      ") m/s: the run has blown up (a speed or force the time step of " +
                      format_double(settings_.time_step) + " s cannot resolve)");
  }
}

}  // namespace nvs::dem
