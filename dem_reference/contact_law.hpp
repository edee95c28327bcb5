// One contact force law assembled from three interchangeable pieces (thesis eq. 2.5-2.7):
//   Normal     elastic normal force and its energy   (normal_hooke.hpp)
//   Damping    normal and tangential dashpots          (restitution_damping.hpp)
//   Tangential spring with history and friction cap    (tangential_cundall_strack.hpp)
// A new law is a new small header with the same members; the engine is written against
// ContactLaw<...> and is compiled for the composition it uses, so no call is virtual.
#pragma once

#include "dem_reference/contact_kinematics.hpp"
#include "dem_reference/contact_parameters.hpp"
#include "dem_reference/normal_hooke.hpp"
#include "dem_reference/restitution_damping.hpp"
#include "dem_reference/tangential_cundall_strack.hpp"

namespace nvs::dem {

template <class Normal, class Damping, class Tangential>
struct ContactLaw {
  Normal normal;
  Damping damping;
  Tangential tangential;

  // `stretch` is the contact's tangential history, updated in place; dt = 0 evaluates the force
  // without advancing it (the first force evaluation of a run).
  ContactForce evaluate(const ContactKinematics& c, Vec3& stretch, double dt) const {
    const double v_n = dot(c.contact_velocity, c.normal);
    const Vec3 v_t = c.contact_velocity - v_n * c.normal;
    const double eta_n = c.dashpot_weight * damping.normal(c.sqrt_m_eff);
    const double f_n = normal.force(c.elastic_overlap) + eta_n * v_n;  // eq. 2.5, pushing along -n
    const Vec3 stretching = c.displacement_velocity - dot(c.displacement_velocity, c.normal) * c.normal;
    const auto t = tangential.force(stretch, c.normal, v_t, stretching, c.dashpot_weight * damping.tangential(c.sqrt_m_eff),
                                    f_n, dt);
    return {t.force - f_n * c.normal, t.force, eta_n * v_n * v_n + t.dissipated_power,
            normal.energy(c.overlap) + t.stored_energy};
  }

  // A contact that opens or closes within the step's kick interval while the overlap at the step
  // is not positive: only the interval-averaged normal force acts; the tangential spring is slack.
  ContactForce opening_or_closing(const ContactKinematics& c) const {
    const double v_n = dot(c.contact_velocity, c.normal);
    const double eta_n = c.dashpot_weight * damping.normal(c.sqrt_m_eff);
    const double f_n = normal.force(c.elastic_overlap) + eta_n * v_n;
    return {-f_n * c.normal, {}, eta_n * v_n * v_n, 0.0};
  }
};

using SpringDashpotLaw = ContactLaw<HookeNormal, RestitutionDamping, CundallStrackTangential>;

inline SpringDashpotLaw spring_dashpot_law(const ContactMaterial& m) {
  return {HookeNormal{m.k_n}, RestitutionDamping::from(m), CundallStrackTangential{tangential_stiffness(m), m.mu}};
}

}  // namespace nvs::dem
