// The soft-sphere DEM engine (thesis chapter 2, sections 2.2-2.3; docs/design.md section 8).
// Solves Newton's and Euler's equations for every sphere (eq. 2.1-2.4) under gravity and the contact
// forces of eq. 2.5-2.7 with other spheres, flat walls and an analytic flexible plate, by velocity
// Verlet (kick-drift-kick) with a fixed step:
//     v += dt/2 F/m, omega += dt/2 T/I;  x += dt v;  F, T at the new positions;  v, omega += dt/2 ...
// The contact forces see the velocities predicted at the new time, v + dt/2 F_old/m (second order;
// the half-step velocity would lag the dashpots by dt/2, a first-order error in the restitution).
// Contacts between particles come from a Verlet list rebuilt when the particles have moved apart
// by up to the skin: their displacements since the build, less a common one, are at most half the
// skin (so a bed that moves as a whole keeps its list); a scene without particle-particle contacts
// builds none. Each list's skin is chosen at its
// build from how long the last one lasted (next_skin): thin where lists last long, thicker where
// the particles spread fast; the forces do not depend on it, only the particle order and so the rounding (the
// choice is made from the state alone, so it is the same on any thread count and after a restart).
// In the frame of a rigid vibrating
// box gravity is replaced by g - a_box(t) and the walls stand still (exact for a rigid box).
// The force loop runs over fixed blocks of particles: each pair's force is computed once, on the
// block of its first particle, and added to its second in a fixed order, so the trajectory is
// bit-for-bit the same on any number of threads. Within a block the contacts that can act are
// collected first and the contact law is evaluated on SIMD lanes of them (contact_batch.hpp). A
// block whose forces are complete is kicked and drifted into the next step in the same pass, so
// one sweep over the particles makes a step.
// In a scene whose only surface is the plate, a particle beyond the rim that moves away from it and
// touches nothing has left for good: under gravity alone it keeps its horizontal velocity and never
// returns over the plate. It is removed at once, and the energy it carries off is kept in the budget
// (not where a force field acts: the gas may carry it back).
// Falling on below the plate it would have widened the list's displacement bound, which then
// expired every few steps.
// A field acting on every particle (the gas: particle_force_field.hpp) adds its force to the body
// force at one place in the force pass, updated every few steps before the pass; the engine
// knows nothing of what it is.
// Outputs: the state, the energy budget (kinetic, potential, stored, dissipated, boundary work),
// the largest overlap and the contact count.
#pragma once

#include "common/units.hpp"
#include "common/worker_team.hpp"
#include "dem_reference/contact_law.hpp"
#include "dem_reference/flexible_plate.hpp"
#include "dem_reference/neighbour_list.hpp"
#include "dem_reference/particle_force_field.hpp"
#include "dem_reference/particles.hpp"
#include "dem_reference/plane_wall.hpp"
#include "dem_reference/run_schedule.hpp"

#include <atomic>
#include <limits>
#include <memory>
#include <optional>
#include <type_traits>
#include <vector>

namespace nvs::dem {

struct EngineSettings {
  double time_step = 0.0;                        // s
  Vec3 gravity{0.0, 0.0, -gravity_acceleration};                 // m/s^2, in the lab frame
  bool particle_contacts = true;                 // false: no neighbour search at all
  double skin = 0.0;                             // m, Verlet skin (the largest, when adaptive)
  bool adaptive_skin = true;                     // each list's skin chosen in [skin / 10, skin]
  std::optional<SinusoidalMotion> frame_motion;  // set: integrate in the frame of a box moving so
  unsigned threads = 1;
  // The end of each step on rows of eight particles where the engine was built with AVX-512
  // (finish_rows.cpp); false: the scalar loop for every particle. The same trajectory bit for bit
  // either way (tested): a switch for that check, not a model choice.
  bool vector_rows = true;
  // For the tests: the first thread's run of blocks cut to a tenth of the work, so that it finishes
  // first and takes blocks from the others at almost every step (steal_blocks). The same
  // trajectory either way: a switch for that check, not a model choice.
  bool uneven_runs = false;
};

struct EnergyBudget {
  double kinetic_translational = 0.0;
  double kinetic_rotational = 0.0;
  double potential = 0.0;           // -sum m g . x (lab gravity)
  double stored = 0.0;              // in the contact springs
  double dissipated = 0.0;          // by dashpots and sliding since the start
  double boundary_work = 0.0;       // done on the particles by moving walls (and the frame's inertial force)
  double removed = 0.0;             // kinetic and potential, carried off by the particles removed
  double gas_work = 0.0;            // done on the particles by the force field (the gas's drag and pressure)
  double mechanical() const { return kinetic_translational + kinetic_rotational + potential + stored; }
  // Constant up to the integration error: what the particles have plus what they lost or carried
  // off minus what they were given.
  double balance() const { return mechanical() + dissipated + removed - boundary_work - gas_work; }
};

// Everything a restart needs to continue bit for bit (checkpoint.hpp writes it).
struct EngineState {
  Particles particles;
  NeighbourList neighbours;
  aligned_vector<Vec3> wall_stretch;  // per particle and surface (walls, then the plate)
  aligned_vector<double> reference_x, reference_y, reference_z;  // positions at the last list build
  double time = 0.0;
  long long steps = 0;
  long long neighbour_builds = 0;
  double skin = 0.0;               // m, of the current neighbour list
  long long list_built_step = 0;   // the step at which it was built
  double dissipated = 0.0, boundary_work = 0.0, stored = 0.0;
  double gas_work = 0.0;           // J, done by the force field since the start
  std::vector<Vec3> field_force;   // N, the force field's force on each particle (empty without one)
  double removed_energy = 0.0;     // J, carried off by the particles that left the plate for good
  long long removed_particles = 0;
  double max_overlap_fraction = 0.0;  // over the whole run
  double last_max_overlap_fraction = 0.0;  // at the last step
  long long contacts = 0;                  // at the last step
  bool forces_ready = false;
};

class Simulation {
 public:
  Simulation(Particles particles, std::vector<PlaneWall> walls, std::optional<FlexiblePlate> plate,
             const ContactMaterial& material, const EngineSettings& settings);
  ~Simulation();

  void advance(long long steps);
  // Gives the engine a field acting on every particle (before the first advance, or after a
  // restore). A scene with one removes no particles beyond the plate's rim (the field may bring
  // them back).
  void set_force_field(std::unique_ptr<ParticleForceField> field);
  ParticleForceField* force_field() { return field_.get(); }
  const ParticleForceField* force_field() const { return field_.get(); }
  const EngineState& state() const { return state_; }
  // Replaces the state by one read from a checkpoint of the same scene (which may have lost
  // particles over the plate's rim since the start).
  void restore(EngineState state);

  double time() const { return state_.time; }
  const Particles& particles() const { return state_.particles; }
  const EngineSettings& settings() const { return settings_; }
  // Whether this build has the rows of EngineSettings::vector_rows, and the switch itself.
  static bool has_vector_rows();
  void set_vector_rows(bool on) { settings_.vector_rows = on; }
  // The switch EngineSettings::uneven_runs (the runs are cut again at once), and the number of
  // runs of blocks taken over by another thread since the start (steal_blocks), for the tests.
  void set_uneven_runs(bool on);
  long long steals() const;
  const std::vector<PlaneWall>& walls() const { return walls_; }
  const std::optional<FlexiblePlate>& plate() const { return plate_; }
  EnergyBudget energy() const;
  // Throws SolverError naming the first bead whose position or velocity is not finite: a run that
  // has blown up stops before its state is written anywhere (or reaches the cell search, whose grid
  // cannot hold an infinite extent).
  void require_finite_state() const;
  std::size_t surface_count() const { return walls_.size() + (plate_ ? 1 : 0); }

 private:
  // The smallest box holding a set of displacement vectors (combined by min and max, so in any order).
  struct DisplacementBox {
    Vec3 low{inf, inf, inf}, high{-inf, -inf, -inf};
    static constexpr double inf = std::numeric_limits<double>::infinity();
    void add(const Vec3& d);
    void add(const DisplacementBox& b);
    double half_diagonal() const;
  };
  struct BlockTally {
    double dissipated = 0.0, boundary_work = 0.0, stored = 0.0, max_overlap = 0.0;
    double gas_work = 0.0;
    double max_move2 = 0.0;             // largest squared move of the block's particles since the wall scan
    DisplacementBox displacements;      // of the block's particles since the list build
    double speed_bound = 0.0;  // largest |vx| + |vy| + |vz| of the block's predicted velocities
    double relative_speed_bound = 0.0;  // largest |v - reference_velocity_|_1 of the same
    double spin_bound = 0.0;            // largest R |w|_1 of the block's predicted angular velocities
    Vec3 velocity_sum;                  // of the same
    long long contacts = 0;
  };
  // The forces of the step and the kick that completes it; with `drift_next` also the first kick
  // and the drift of the next step (see finish_block).
  void compute_forces(double spring_dt, bool drift_next);
  struct ContactScratch;
  // Pairs whose second particle is at or beyond `scatter_end` leave their reaction in pair_force_
  // (the particle belongs to another thread's blocks), as do those of a gathering particle.
  void forces_on_block(std::size_t block, double spring_dt, std::size_t scatter_end, ContactScratch& scratch);
  void forces_on_particles(std::size_t first, std::size_t last, double spring_dt, std::size_t scatter_end,
                           ContactScratch& scratch, BlockTally& tally);
  // forces_on_block, then finish_block, or for a shared block its own forces kept for the second pass.
  void force_block(std::size_t block, double spring_dt, std::size_t scatter_end, bool drift_next, ContactScratch& scratch);
  // Thread `run`'s part of the force pass: its own run of blocks, claimed one at a time, then what
  // it can take over from the others' (steal_blocks). Returns the modelled work it did.
  double force_run(std::size_t run, double spring_dt, bool drift_next);
  double steal_blocks(std::size_t thief, std::size_t victim, double spring_dt, bool drift_next);
  // `own_force` and `own_torque` hold the block's forces from forces_on_block, by place in the block.
  void finish_block(std::size_t block, bool drift_next, const Vec3* own_force, const Vec3* own_torque);
  void kick_drift_block(std::size_t block);
  // The first kick and the drift of one particle, and what the drift tells of the next step; a and
  // b are dt/2 over its mass and its moment of inertia.
  struct DriftTally {
    double max_move2 = 0.0, speed_bound = 0.0, relative_speed_bound = 0.0, spin_bound = 0.0;
    DisplacementBox displacements;
    Vec3 velocity_sum;
  };
  void kick_drift(std::size_t i, double a, double b, const Vec3& f, const Vec3& t, const Vec3& x, Vec3 v, Vec3 w, DriftTally& drifted);
  void record_drift(std::size_t block, const DriftTally& drifted);
  // The reactions on j of the pairs in which it is second, summed in increasing order of the first
  // particle, from pair_force_ (for a particle of gathers_reactions_).
  void gather_reactions(std::size_t j, Vec3& force, Vec3& torque) const;
  // finish_block with the drift on the block's whole rows of eight particles where the machine has
  // AVX-512 (rows_avx512.hpp); returns the first particle left for the scalar loop.
  std::size_t finish_rows(std::size_t block, bool kick, const Vec3* own_force, const Vec3* own_torque, DriftTally& drifted);
  void mark_shared_blocks();
  // Reorders the particles by cell and builds the list; `departed` (if given) flags particles to
  // remove on the way.
  void rebuild_neighbours(const std::vector<std::uint8_t>* departed = nullptr);
  bool list_expired() const;
  // Flags the particles that have left the plate for good (see the file's opening comment); false
  // if there are none.
  bool find_departed(std::vector<std::uint8_t>& departed) const;
  // Removes the flagged particles (in a scene without a neighbour list; with one, rebuild_neighbours).
  void remove_departed(const std::vector<std::uint8_t>& departed);
  // Their energy at the step under way, added to the budget: gravity alone acts on them (no
  // particle is removed where a force field acts), so their velocity at the step is the half-step
  // one plus dt/2 g.
  void account_departed(const std::vector<std::uint8_t>& departed);
  // Keeps the particles `order` lists, in that order (all of them, or all but the departed), with
  // everything the engine holds per particle.
  void keep_particles(const std::vector<std::uint32_t>& order);
  // Sizes the per-particle work arrays for the current particles (the block tallies keep the
  // bounds they held, which stay valid for a subset).
  void size_particle_arrays();
  bool removes_departed_ = false;  // the plate is the only surface, and no field acts
  // The field's forces for the step at hand (from where the particles are), before its force pass;
  // `advance`: the field's own state is first brought to the step.
  void update_field(bool advance);
  std::unique_ptr<ParticleForceField> field_;
  ParticleSnapshot field_snapshot_;
  std::vector<Vec3> field_force_spare_;
  std::vector<std::uint8_t> departed_;
  double next_skin() const;
  Vec3 effective_gravity(double t) const;
  std::size_t block_end(std::size_t block) const;

  // A wall where it is at the current step.
  struct SurfaceNow {
    Vec3 point, inward, velocity;
    double speed_bound = 0.0;  // |v|_1
  };
  void sync_contact_flags();
  void choose_wall_scan(double spring_dt);
  void split_blocks();
  // task(block) or task(block, thread); `thread` numbers the contiguous run of blocks, which one
  // thread works through at a time (its scratch space).
  template <class Task>
  void for_each_block(const Task& task) {
    team_->for_each_block(schedule_.runs(), [&](std::size_t t) {
      for (std::size_t b = schedule_.first_block(t); b < schedule_.end_block(t); ++b) {
        if constexpr (std::is_invocable_v<Task, std::size_t, std::size_t>) {
          task(b, t);
        } else {
          task(b);
        }
      }
    });
  }
  double block_work(std::size_t block) const;
  // Chunks of rows per thread in the per-pair set-up after a build (as in the build itself).
  static constexpr std::size_t chunks_per_thread = 4;

  std::vector<PlaneWall> walls_;
  std::vector<SurfaceNow> walls_now_;
  Vec3 gravity_now_;  // effective_gravity at the current step
  double plate_secant_ = 1.0;  // bound on 1 / cos(theta) of the plate's normal
  double speed_bound_ = 0.0;
  double spin_bound_ = 0.0;  // the largest R |w|_1 at this step: bounds the rounding of a contact's v_n
  // A pair approaches at most at |v_i - v_j|_1 <= |v_i - V|_1 + |v_j - V|_1 for any common V. With V
  // the particles' mean velocity at the previous step, the bound stays small when the bed moves as
  // one (in flight, the Faraday box's whole bed), where |v|_1 alone does not.
  Vec3 reference_velocity_;                 // V of the drift now under way
  aligned_vector<double> relative_speed_;   // |v_step - V|_1 of each particle, packed with it
  double relative_speed_bound_ = 0.0;       // the largest of these at this step
  void choose_reference_velocity();
  // Whether a pair had a force (1: contact, 2: opening or closing, 0: none) and which surfaces a
  // particle touched in the last step: only these springs need resetting and gathering.
  std::vector<std::uint8_t> pair_active_;
  std::vector<double> pair_sqrt_m_eff_;    // sqrt(m_i m_j / (m_i + m_j)) of each listed pair
  std::vector<double> pair_inv_diameter_;  // 1 / (2 min(R_i, R_j)) of each listed pair
  std::vector<double> sqrt_mass_;          // of each particle (its sqrt(m_eff) against a wall)
  aligned_vector<std::uint32_t> wall_active_;
  // The walls each particle can reach before the next scan (bit w: walls_[w]): a wall whose gap
  // exceeded wall_scan_gap_ at the scan cannot close it while the particle has moved less than
  // that gap less the wall's travel since (the drift tracks each particle's move from where it was
  // at the scan), so the force loop tests only these walls. A scan tests every wall: after a list
  // build (which reorders the particles), when a particle or a wall has moved too far, and every
  // step in a scene without a neighbour list.
  aligned_vector<std::uint32_t> wall_candidates_;
  bool scan_walls_ = true, walls_scanned_since_build_ = false;
  double wall_scan_gap_ = 0.0;
  aligned_vector<double> scan_x_, scan_y_, scan_z_;  // positions at the last scan
  double largest_move_ = 0.0;                        // of any particle since then
  std::vector<Vec3> wall_scan_point_;  // each wall's point at the last scan
  std::optional<FlexiblePlate> plate_;
  SpringDashpotLaw law_;
  EngineSettings settings_;
  EngineState state_;
  std::vector<BlockTally> tallies_;
  // Each particle packed for the force loop by the drift into one record of two cache lines: where
  // it is, and its velocities predicted at the step (for the dashpots) and at the half step (for
  // the tangential spring's stretch). A neighbour's data is then two adjacent lines, one stream.
  struct Placement {
    double x, y, z, r;
  };
  struct Motion {
    Vec3 v_step, w_step, v_half, w_half;
  };
  struct alignas(64) Packed {
    Placement at;
    Motion motion;
  };
  static_assert(sizeof(Packed) == 2 * cache_line);
  void pack(std::size_t i, const Vec3& v_step, const Vec3& w_step);
  // Rows of `width` values put in the order `order` gives, through `spare`, the buffer of the last
  // reordering: a fresh one costs page faults at every list build (the two large arrays took 1.7 ms
  // of the Faraday box's 3.3 ms of serial time per build in flight, 0.2 ms kept, measured).
  template <class T>
  static void permute_rows(aligned_vector<T>& values, const std::vector<std::uint32_t>& order, std::size_t width,
                           aligned_vector<T>& spare);
  aligned_vector<Packed> packed_, packed_spare_;
  aligned_vector<Vec3> wall_stretch_spare_;
  aligned_vector<double> relative_speed_spare_;
  // Between the steps of a call to advance the packed records hold the positions and half-step
  // velocities, and Particles' x, v and w are left behind (two streams fewer of each in the
  // per-particle loops); sync_particles brings them up to date where they are read (the
  // velocities too unless the caller has written them).
  bool particles_behind_ = false;
  void sync_particles(bool velocities = true);
  // Each listed pair's force on its first particle and n x F_t (the torque per radius), read back by
  // the second particle's gather.
  struct PairForce {
    Vec3 force, arm;
  };
  std::vector<PairForce> pair_force_;
  // A block is finished (its reactions summed, kicked, and drifted into the next step) as soon as
  // its own forces are done, in the same pass: every pair acting on its particles belongs to an
  // earlier block or to itself, and no later block reads it. That holds within a thread's run of
  // blocks; a block with a partner of an earlier thread's particle is `shared` and waits for all
  // threads. The pair loop adds each reaction to the second particle at once, in increasing order
  // of the first; a particle whose first partner is another thread's instead gathers pair_force_
  // in the same order after the wait, so the sums are the same bit for bit on any number of threads.
  aligned_vector<Vec3> reaction_force_, reaction_torque_;
  // The own forces of the blocks that wait for another thread's reactions (block_shared_).
  aligned_vector<Vec3> shared_force_, shared_torque_;
  // Per particle: the lowest particle whose row lists it (no_partner if none), set at each build.
  std::vector<std::uint32_t> first_partner_;
  static constexpr std::uint32_t no_partner = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> block_first_partner_;  // per block: the least first_partner_ of its particles
  std::vector<std::uint32_t> block_reach_;          // per block: the last partner of its rows (0 if none)
  std::vector<std::uint8_t> gathers_reactions_;  // per particle: a first partner in an earlier thread's run
  std::vector<std::uint8_t> block_shared_;       // per block: holds such a particle
  // A thread that has finished its run takes over the tail of another's (RunSchedule::take). The
  // end it takes is beyond every partner of the blocks the owner has claimed, so the owner has
  // added no reaction to a taken particle; the owner leaves the reactions on taken particles in
  // pair_force_ from then on (scatter_end), and a taken particle with a partner left to the owner
  // gathers them after the wait, in the same order as always: the same sums bit for bit. The flags
  // set for the taken run are put back after the step.
  struct Takeover {
    std::vector<std::uint32_t> gathering, shared;  // particles and blocks flagged for this step
    long long count = 0;
  };
  std::vector<Takeover> takeovers_;  // per thief
  std::unique_ptr<WorkerTeam> team_;
  std::vector<std::unique_ptr<ContactScratch>> scratch_;  // one per thread
  // Thread t runs blocks [first_block(t), end_block(t)), cut by a model of each block's work
  // (block_work) and each run's measured pace (run_schedule.hpp); the work is counted at each step,
  // so a build's reordering does not spoil the pace.
  RunSchedule schedule_;
};

// Number of particles per block of the force loop (fixed: it sets the summation order), and per
// batch of contacts evaluated together within a block (its contacts stay in the first-level cache;
// the batch sets the order of the energy tallies' sums, not of any force's, so it does not change a
// trajectory).
inline constexpr std::size_t particles_per_block = 64;
inline constexpr std::size_t particles_per_batch = 32;

}  // namespace nvs::dem
