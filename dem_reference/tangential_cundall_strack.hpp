// Tangential law: the Cundall-Strack spring of thesis eq. 2.6 with its Coulomb cap, eq. 2.7.
// The spring's stretch xi is the contact's history: it grows by the tangential displacement of the
// contact point over the step (its half-step velocity times dt), is turned into the
// current tangent plane (keeping its length, so a rolling pair does not lose stored energy), and
// gives F_t = -k_t xi - eta_t v_t. When |F_t| > mu |F_n| the contact slides: F_t is cut to
// mu |F_n| and xi is reset to the stretch that force implies, xi = -(F_t + eta_t v_t) / k_t.
#pragma once

#include "dem_reference/vec3.hpp"

#include <cmath>

namespace nvs::dem {

struct CundallStrackTangential {
  double k_t = 0.0;  // N/m
  double mu = 0.0;
  double inv_k_t = 0.0;  // 1 / k_t (0 when k_t = 0)

  CundallStrackTangential(double stiffness, double friction)
      : k_t(stiffness), mu(friction), inv_k_t(stiffness > 0.0 ? 1.0 / stiffness : 0.0) {}

  struct Result {
    Vec3 force;
    double dissipated_power = 0.0;
    double stored_energy = 0.0;
  };

  // v_t: tangential contact velocity at the step (for the dashpot); stretching: at the half step.
  Result force(Vec3& stretch, const Vec3& normal, const Vec3& v_t, const Vec3& stretching, double eta_t,
               double normal_force, double dt) const {
    stretch += dt * stretching;
    const double length2_before = norm_squared(stretch);
    if (length2_before > 0.0) {
      // Projecting out the normal part s = xi.n shortens xi by the factor sqrt(1 - x), x = s^2/|xi|^2;
      // the contact turns little in a step (x ~ (omega dt)^2), where the series of 1/sqrt(1 - x)
      // to x^2 is exact to rounding (x < 1e-5 leaves ~x^3 < 1e-15).
      constexpr double series_limit = 1e-5;
      const double s_n = dot(stretch, normal);
      const double x = s_n * s_n / length2_before;
      stretch -= s_n * normal;
      if (x < series_limit) {
        stretch *= 1.0 + x * (0.5 + 0.375 * x);
      } else if (x < 1.0) {
        stretch *= 1.0 / std::sqrt(1.0 - x);
      }
    }
    Vec3 f = -(k_t * stretch + eta_t * v_t);
    const double limit = mu * std::abs(normal_force);
    const double magnitude2 = norm_squared(f);
    if (magnitude2 > limit * limit) {
      f *= limit / std::sqrt(magnitude2);
      stretch = -inv_k_t * (f + eta_t * v_t);
      return {f, -dot(f, v_t), 0.5 * k_t * norm_squared(stretch)};
    }
    return {f, eta_t * norm_squared(v_t), 0.5 * k_t * norm_squared(stretch)};
  }
};

}  // namespace nvs::dem
