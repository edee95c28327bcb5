#include "dem_reference/contact_parameters.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace nvs::dem {

namespace {

// (2/7) m_eff: effective mass of the tangential contact oscillator of two solid spheres.
constexpr double tangential_mass_factor = 2.0 / 7.0;

double log_term(double e) {
  const double l = std::log(e);
  return std::numbers::pi * std::numbers::pi + l * l;
}

void require_restitution(double e, std::string_view where, std::string_view name) {
  if (!std::isfinite(e) || e <= 0.0 || e > 1.0) {
    throw InputError(std::string(where) + std::string(name) + " = " + format_double(e) + ": must lie in (0, 1]");
  }
}

}  // namespace

void validate_contact_material(const ContactMaterial& m, std::string_view where) {
  require_restitution(m.e_n, where, "e_n");
  require_restitution(m.e_t, where, "e_t");
  if (!std::isfinite(m.mu) || m.mu < 0.0) {
    throw InputError(std::string(where) + "mu = " + format_double(m.mu) + ": must be non-negative and finite");
  }
  if (!std::isfinite(m.k_n) || m.k_n <= 0.0) {
    throw InputError(std::string(where) + "k_n = " + format_double(m.k_n) + ": must be positive and finite");
  }
}

double restitution_damping_factor(double e) { return -std::log(e) / std::sqrt(log_term(e)); }

double tangential_stiffness(const ContactMaterial& m) {
  return tangential_mass_factor * m.k_n * log_term(m.e_t) / log_term(m.e_n);
}

double stiffness_for_overlap(double m_eff, double impact_speed, double max_overlap) {
  return m_eff * impact_speed * impact_speed / (max_overlap * max_overlap);
}

double contact_time(const ContactMaterial& m, double m_eff) {
  const double omega_d = std::sqrt(m.k_n / m_eff) * std::numbers::pi / std::sqrt(log_term(m.e_n));
  return std::numbers::pi / omega_d;
}

double stable_time_step(const ContactMaterial& m, double m_eff) {
  const double omega_n = std::sqrt(m.k_n / m_eff);
  const double omega_t = std::sqrt(tangential_stiffness(m) / (tangential_mass_factor * m_eff));
  return 2.0 / std::max(omega_n, omega_t);
}

}  // namespace nvs::dem
