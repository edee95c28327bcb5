// What every contact law sees of one contact (thesis eq. 2.5-2.7): the unit normal n from the
// particle towards its partner (another particle or a wall), the overlap delta_n > 0, the velocity
// of the particle's contact point relative to the partner's, and sqrt(m_eff). And what a law returns:
// the force on the particle, the part of it that is tangential (for the torque of eq. 2.4), the
// power it dissipates and the energy stored in its springs.
#pragma once

#include "dem_reference/vec3.hpp"

namespace nvs::dem {

struct ContactKinematics {
  Vec3 normal;              // unit, from the particle to its partner
  double overlap = 0.0;     // delta_n at the step
  Vec3 contact_velocity;    // of the particle's contact point relative to the partner's, at the step
  // The same at the half step: dt times it is the contact point's relative displacement over the
  // step, by which the tangential spring stretches (midpoint rule, second order).
  Vec3 displacement_velocity;
  double sqrt_m_eff = 0.0;  // sqrt(m_a m_b / (m_a + m_b)); sqrt(m_a) against a wall
  // The interval averages of contact_window.hpp: the overlap the spring acts with and the share of
  // the step the dashpot acts; delta_n and 1 except in the steps where the contact opens or closes.
  double elastic_overlap = 0.0;
  double dashpot_weight = 1.0;
};

struct ContactForce {
  Vec3 force;                    // on the particle; the partner feels -force
  Vec3 tangential;               // tangential part of force
  double dissipated_power = 0.0; // by the dashpots and by sliding (W)
  double stored_energy = 0.0;    // in the normal and tangential springs (J)
};

}  // namespace nvs::dem
