// Damping law: the normal and tangential dashpots of thesis eq. 2.5-2.6, with coefficients that
// give the restitution coefficients e_n and e_t whatever the contact's effective mass
// (contact_parameters.hpp): eta_n = 2 beta(e_n) sqrt(k_n) sqrt(m_eff),
// eta_t = 2 beta(e_t) sqrt((2/7) k_t) sqrt(m_eff).
#pragma once

#include "dem_reference/contact_parameters.hpp"

#include <cmath>

namespace nvs::dem {

struct RestitutionDamping {
  double normal_factor = 0.0;      // 2 beta(e_n) sqrt(k_n)
  double tangential_factor = 0.0;  // 2 beta(e_t) sqrt((2/7) k_t)

  static RestitutionDamping from(const ContactMaterial& m) {
    return {2.0 * restitution_damping_factor(m.e_n) * std::sqrt(m.k_n),
            2.0 * restitution_damping_factor(m.e_t) * std::sqrt(2.0 / 7.0 * tangential_stiffness(m))};
  }
  template <class T>
  T normal(const T& sqrt_m_eff) const { return normal_factor * sqrt_m_eff; }
  template <class T>
  T tangential(const T& sqrt_m_eff) const { return tangential_factor * sqrt_m_eff; }
};

}  // namespace nvs::dem
