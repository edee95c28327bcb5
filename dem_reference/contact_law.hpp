// One contact force law assembled from three interchangeable pieces (thesis eq. 2.5-2.7):
//   Normal     elastic normal force and its energy   (normal_hooke.hpp)
//   Damping    normal and tangential dashpots          (restitution_damping.hpp)
//   Tangential spring with history and friction cap    (tangential_cundall_strack.hpp)
// A new law is a new small header with the same members; the engine is written against
// ContactLaw<...> and is compiled for the composition it uses, so no call is virtual. Each piece is
// a template over the number type, double for one contact or a SIMD lane of contacts (lanes.hpp),
// and writes its cases as selections, so the engine evaluates whole lanes (contact_batch.hpp).
#pragma once

#include "dem_reference/contact_kinematics.hpp"
#include "dem_reference/contact_parameters.hpp"
#include "dem_reference/lanes.hpp"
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
  // without advancing it (the first force evaluation of a run). A contact whose overlap at the step
  // is not positive opens or closes within the step's kick interval: only the interval-averaged
  // normal force acts on it (contact_window.hpp), and its tangential spring is slack.
  template <class T>
  [[gnu::always_inline]] ContactForce<T> evaluate(const ContactKinematics<T>& c, Vector3<T>& stretch, double dt) const {
    const T zero(0.0);
    const T v_n = dot(c.contact_velocity, c.normal);
    const Vector3<T> v_t = c.contact_velocity - v_n * c.normal;
    const T eta_n = c.dashpot_weight * damping.normal(c.sqrt_m_eff);
    const T f_n = normal.force(c.elastic_overlap) + eta_n * v_n;  // eq. 2.5, pushing along -n
    const Vector3<T> stretching = c.displacement_velocity - dot(c.displacement_velocity, c.normal) * c.normal;
    const auto t = tangential.force(stretch, c.normal, v_t, stretching, c.dashpot_weight * damping.tangential(c.sqrt_m_eff),
                                    f_n, dt);
    const auto touching = c.overlap > zero;
    const Vector3<T> f_t = choose(touching, t.force, Vector3<T>{});
    stretch = choose(touching, stretch, Vector3<T>{});
    return {f_t - f_n * c.normal, f_t, eta_n * v_n * v_n + choose(touching, t.dissipated_power, zero),
            choose(touching, normal.energy(c.overlap) + t.stored_energy, zero)};
  }
};

using SpringDashpotLaw = ContactLaw<HookeNormal, RestitutionDamping, CundallStrackTangential>;

inline SpringDashpotLaw spring_dashpot_law(const ContactMaterial& m) {
  return {HookeNormal{m.k_n}, RestitutionDamping::from(m), CundallStrackTangential{tangential_stiffness(m), m.mu}};
}

}  // namespace nvs::dem
