// Contact parameters from restitution coefficients (thesis section 2.3.1; docs/design.md
// section 8.2), by the convention of the Twente discrete particle model (Deen et al. 2007):
//     eta_n = 2 sqrt(m_eff k_n) beta(e_n),              beta(e) = -ln e / sqrt(pi^2 + ln^2 e),
//     k_t   = (2/7) k_n (pi^2 + ln^2 e_t) / (pi^2 + ln^2 e_n),
//     eta_t = 2 sqrt((2/7) m_eff k_t) beta(e_t).
// With these, a linear spring-dashpot contact that lasts until the overlap returns to zero rebounds
// with exactly e_n, and a sticking contact (whose tangential oscillator has the effective mass
// (2/7) m_eff of two solid spheres) reverses its tangential contact velocity with e_t over the same
// contact time. The stiffness is chosen for a stated largest overlap at a stated impact speed; the
// time step is a stated fraction of the contact time.
#pragma once

#include <string_view>

namespace nvs::dem {

struct ContactMaterial {
  double e_n = 0.9;   // normal restitution, in (0, 1]
  double e_t = 0.33;  // tangential restitution (sticking contacts), in (0, 1]
  double mu = 0.2;    // Coulomb friction coefficient, >= 0
  double k_n = 0.0;   // normal stiffness (N/m)
};

// InputError naming the value (prefixed by `where`) unless 0 < e_n, e_t <= 1, mu >= 0, k_n > 0.
void validate_contact_material(const ContactMaterial& material, std::string_view where);

// beta(e) above; 0 for e = 1.
double restitution_damping_factor(double e);

// k_t of the convention above.
double tangential_stiffness(const ContactMaterial& material);

// k_n for which an undamped head-on impact at relative speed v of a contact with effective mass
// m_eff reaches the overlap delta_max: k_n = m_eff v^2 / delta_max^2 (damping only lowers it).
double stiffness_for_overlap(double m_eff, double impact_speed, double max_overlap);

// Duration of a normal contact, pi / omega_d with omega_d the damped angular frequency
// sqrt(k_n / m_eff) pi / sqrt(pi^2 + ln^2 e_n).
double contact_time(const ContactMaterial& material, double m_eff);

// Largest stable velocity-Verlet step of the stiffest contact oscillator, 2 / omega_max, with
// omega_max the larger of the normal sqrt(k_n / m_eff) and tangential sqrt(k_t / ((2/7) m_eff)).
double stable_time_step(const ContactMaterial& material, double m_eff);

}  // namespace nvs::dem
