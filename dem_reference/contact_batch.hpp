// The contacts of one batch of particles, laid out for the vector units. The force loop
// (simulation.cpp) collects every particle pair and wall close enough to act in the step, writes
// what the contact law needs per component into contiguous arrays, and evaluates the law
// (contact_law.hpp, thesis eq. 2.5-2.7) on whole SIMD lanes of contacts (lanes.hpp), with no branch
// per contact: the law's cases (closing, opening, sticking, sliding) are per-lane selections.
// The collecting pass writes each contact's normal, overlap and contact-point velocities itself
// (for a pair it has the distance from its reach test); evaluate_contacts applies the window, the
// law and the tallies.
// The results (force on the particle, n x F_t, the updated spring, the dashpot weight) are read
// back per contact in the order they were written, so each particle's force is summed in a fixed
// order and the trajectory does not depend on the number of threads.
#pragma once

#include "dem_reference/cache_aligned.hpp"
#include "dem_reference/contact_window.hpp"
#include "dem_reference/lanes.hpp"

#include <algorithm>
#include <cstddef>

namespace nvs::dem {

// A batch of contacts stored lane by lane: `Lane` holds lane_count contacts, each quantity in a
// SIMD register's worth of contiguous doubles, so the vector code loads whole registers.
template <class Lane>
class LaneBatch {
 public:
  std::size_t size() const { return size_; }
  std::size_t lane_total() const { return (size_ + lane_count - 1) / lane_count; }
  // Room for n contacts, written through data() (contact k: lane k / lane_count, place
  // k % lane_count) and then declared by resize: the force loop knows a batch's largest contact
  // count beforehand, so it writes with no check per contact.
  Lane* reserve(std::size_t n) {
    const std::size_t lanes = (n + lane_count - 1) / lane_count;
    if (lanes_.size() < lanes) lanes_.resize(lanes);
    return lanes_.data();
  }
  void resize(std::size_t n) { size_ = n; }
  Lane& lane(std::size_t g) { return lanes_[g]; }
  const Lane& lane(std::size_t g) const { return lanes_[g]; }

 private:
  aligned_vector<Lane> lanes_;
  std::size_t size_ = 0;
};

using LaneArray = double[lane_count];
inline Lanes load(const LaneArray& a) { return Lanes(a, stdx::vector_aligned); }
inline Vector3<Lanes> load(const LaneArray& x, const LaneArray& y, const LaneArray& z) { return {load(x), load(y), load(z)}; }
inline void store(const Lanes& v, LaneArray& a) { v.copy_to(a, stdx::vector_aligned); }
inline void store(const Vector3<Lanes>& v, LaneArray& x, LaneArray& y, LaneArray& z) {
  store(v.x, x);
  store(v.y, y);
  store(v.z, z);
}

// What the contact law reads and writes, for lane_count contacts.
struct alignas(64) ContactLane {
  // In: unit normal (particle -> partner), overlap, contact-point velocity at the step and at the
  // half step, sqrt(m_eff), 1 / (2 R_min) (for the overlap as a fraction of a diameter).
  LaneArray nx, ny, nz, overlap, vx, vy, vz, hx, hy, hz, sqrt_m_eff, inv_diameter;
  LaneArray sx, sy, sz;  // in and out: the tangential spring
  // Out: the force on the particle, n x F_t (the torque per radius) and the dashpot weight
  // (0: the contact exerts no force in this step).
  LaneArray fx, fy, fz, ax, ay, az, weight;
};
using ContactBatch = LaneBatch<ContactLane>;

// The contact window and the law on every contact of the batch; the padding past size() is computed
// and ignored.
template <class Law>
ContactTally evaluate_contacts(const Law& law, ContactBatch& c, double dt) {
  const Lanes zero(0.0), lane_index([](std::size_t lane) { return static_cast<double>(lane); });
  Lanes dissipated = zero, stored = zero, max_fraction = zero, contacts = zero;
  const std::size_t n = c.size();
  for (std::size_t g = 0; g < c.lane_total(); ++g) {
    ContactLane& cl = c.lane(g);
    const LaneMask real = lane_index + static_cast<double>(g * lane_count) < static_cast<double>(n);
    ContactKinematics<Lanes> kin{load(cl.nx, cl.ny, cl.nz), load(cl.overlap), load(cl.vx, cl.vy, cl.vz),
                                 load(cl.hx, cl.hy, cl.hz), load(cl.sqrt_m_eff), zero, zero};
    const ContactWindow<Lanes> window = contact_window(kin.overlap, dot(kin.contact_velocity, kin.normal), dt);
    kin.elastic_overlap = window.elastic_overlap;
    kin.dashpot_weight = window.dashpot_weight;
    Vector3<Lanes> stretch = load(cl.sx, cl.sy, cl.sz);
    const ContactForce<Lanes> f = law.evaluate(kin, stretch, dt);
    store(stretch, cl.sx, cl.sy, cl.sz);
    store(f.force, cl.fx, cl.fy, cl.fz);
    store(cross(kin.normal, f.tangential), cl.ax, cl.ay, cl.az);
    store(window.dashpot_weight, cl.weight);
    const LaneMask touching = real && kin.overlap > zero;
    stdx::where(real, dissipated) += f.dissipated_power;
    stdx::where(touching, stored) += f.stored_energy;
    stdx::where(touching, max_fraction) = stdx::max(max_fraction, kin.overlap * load(cl.inv_diameter));
    stdx::where(touching, contacts) += 1.0;
  }
  return {stdx::reduce(dissipated), stdx::reduce(stored), stdx::hmax(max_fraction), static_cast<long long>(stdx::reduce(contacts))};
}

}  // namespace nvs::dem
