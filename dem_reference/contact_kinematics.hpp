// What every contact law sees of one contact (thesis eq. 2.5-2.7): the unit normal n from the
// particle towards its partner (another particle or a wall), the overlap delta_n, the velocity
// of the particle's contact point relative to the partner's, and sqrt(m_eff). And what a law returns:
// the force on the particle, the part of it that is tangential (for the torque of eq. 2.4), the
// power it dissipates and the energy stored in its springs. T is double for one contact or a SIMD
// lane of contacts (lanes.hpp).
#pragma once

#include "dem_reference/vec3.hpp"

namespace nvs::dem {

template <class T>
struct ContactKinematics {
  Vector3<T> normal;            // unit, from the particle to its partner
  T overlap{};                  // delta_n at the step
  Vector3<T> contact_velocity;  // of the particle's contact point relative to the partner's, at the step
  // The same at the half step: dt times it is the contact point's relative displacement over the
  // step, by which the tangential spring stretches (midpoint rule, second order).
  Vector3<T> displacement_velocity;
  T sqrt_m_eff{};  // sqrt(m_a m_b / (m_a + m_b)); sqrt(m_a) against a wall
  // The interval averages of contact_window.hpp: the overlap the spring acts with and the share of
  // the step the dashpot acts; delta_n and 1 except in the steps where the contact opens or closes.
  T elastic_overlap{};
  T dashpot_weight{};
};

template <class T>
struct ContactForce {
  Vector3<T> force;       // on the particle; the partner feels -force
  Vector3<T> tangential;  // tangential part of force
  T dissipated_power{};   // by the dashpots and by sliding (W)
  T stored_energy{};      // in the normal and tangential springs (J)
};

// The sums over the contacts of a block.
struct ContactTally {
  double dissipated_power = 0.0, stored_energy = 0.0, max_overlap_fraction = 0.0;
  long long contacts = 0;  // with a positive overlap
};

}  // namespace nvs::dem
