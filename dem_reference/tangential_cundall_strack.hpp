// Tangential law: the Cundall-Strack spring of thesis eq. 2.6 with its Coulomb cap, eq. 2.7.
// The spring's stretch xi is the contact's history: it grows by the tangential displacement of the
// contact point over the step (its half-step velocity times dt), is turned into the
// current tangent plane (keeping its length, so a rolling pair does not lose stored energy), and
// gives F_t = -k_t xi - eta_t v_t. When |F_t| > mu |F_n| the contact slides: F_t is cut to
// mu |F_n| and xi is reset to the stretch that force implies, xi = -(F_t + eta_t v_t) / k_t.
// Written for one contact or a lane of contacts (T = double or Lanes): the cases are selections.
#pragma once

#include "dem_reference/lanes.hpp"

#include <cmath>

namespace nvs::dem {

struct CundallStrackTangential {
  double k_t = 0.0;  // N/m
  double mu = 0.0;
  double inv_k_t = 0.0;  // 1 / k_t (0 when k_t = 0)

  CundallStrackTangential(double stiffness, double friction)
      : k_t(stiffness), mu(friction), inv_k_t(stiffness > 0.0 ? 1.0 / stiffness : 0.0) {}

  template <class T>
  struct Result {
    Vector3<T> force;
    T dissipated_power{};
    T stored_energy{};
  };

  // v_t: tangential contact velocity at the step (for the dashpot); stretching: at the half step.
  // Always inlined (as are contact_window and ContactLaw::evaluate): a call on lanes passes every
  // vector through memory, which cost 10 % of the force loop (measured).
  template <class T>
  [[gnu::always_inline]] Result<T> force(Vector3<T>& stretch, const Vector3<T>& normal, const Vector3<T>& v_t, const Vector3<T>& stretching,
                  const T& eta_t, const T& normal_force, double dt) const {
    using std::abs;
    using std::sqrt;
    const T zero(0.0), one(1.0);
    stretch += dt * stretching;
    const T length2_before = norm_squared(stretch);
    // Projecting out the normal part s = xi.n shortens xi by the factor sqrt(1 - x), x = s^2/|xi|^2;
    // the contact turns little in a step (x ~ (omega dt)^2), where the series of 1/sqrt(1 - x)
    // to x^2 is exact to rounding (x < 1e-5 leaves ~x^3 < 1e-15). A spring with no length left
    // after the projection (x = 1) stays as it is.
    constexpr double series_limit = 1e-5;
    const T s_n = dot(stretch, normal);
    const T x = choose(length2_before > zero, s_n * s_n / length2_before, zero);
    stretch -= s_n * normal;
    // The square roots and divisions of the rare cases (a turn beyond the series, a sliding contact)
    // only where a contact of the lane needs them (pressed bed 1.01 times faster).
    T factor = one + x * (0.5 + 0.375 * x);
    const auto beyond_series = !(x < series_limit);
    if (any_of(beyond_series)) factor = choose(beyond_series, choose(x < one, one / sqrt(one - x), one), factor);
    stretch *= factor;
    Vector3<T> f = -(k_t * stretch + eta_t * v_t);
    const T limit = mu * abs(normal_force);
    const T magnitude2 = norm_squared(f);
    const auto sliding = magnitude2 > limit * limit;
    if (any_of(sliding)) {
      f = choose(sliding, (limit / sqrt(magnitude2)) * f, f);
      stretch = choose(sliding, -inv_k_t * (f + eta_t * v_t), stretch);
    }
    return {f, choose(sliding, -dot(f, v_t), eta_t * norm_squared(v_t)), 0.5 * k_t * norm_squared(stretch)};
  }
};

}  // namespace nvs::dem
