// When a contact opens or closes inside a time step. Velocity Verlet applies each step's force over
// the kick interval [t - dt/2, t + dt/2]. Over that interval the overlap moves as
// delta(t + s) = delta + v_n s (v_n the normal approach speed), and a force that switches on at
// delta = 0 acts only during part of it; evaluating it at the step alone makes each impact's impulse
// wrong by an amount that depends on where in a step the contact opened (measured: 1.4 % error in the
// restitution at e_n = 0.5 and 50 steps per contact, changing sign with the phase) and makes the
// energy of an elastic bed drift. Each step's force is therefore the interval average:
//   - the dashpot eta_n v_n (which jumps at delta = 0) is weighted by the share of the interval in
//     contact, w = clamp(1/2 + delta / (|v_n| dt), 0, 1);
//   - the linear spring k_n max(delta, 0) averages to k_n delta_eff with
//     delta_eff = delta for delta >= u, (delta + u)^2 / (4 u) for |delta| < u, 0 below; u = |v_n| dt/2.
// Both are exact for an overlap linear in time over the interval, and equal the plain forces once the
// contact is more than half a step old. They hold on both sides of a contact: an approaching pair
// with delta < 0 touches in the interval's second half, a separating one touched in its first.
// dt = 0 (the first force evaluation of a run, which advances nothing) gives the plain forces.
// Written for one contact (T = double) or a lane of contacts (T = Lanes, lanes.hpp).
#pragma once

#include "dem_reference/lanes.hpp"

#include <cmath>

namespace nvs::dem {

template <class T>
struct ContactWindow {
  T elastic_overlap{};  // delta_eff
  T dashpot_weight{};   // w; 0 where the contact exerts no force in this step
};

template <class T>
[[gnu::always_inline]] inline ContactWindow<T> contact_window(const T& overlap, const T& normal_speed, double dt) {
  using std::abs;
  const T zero(0.0), one(1.0);
  if (dt == 0.0) return {choose(overlap > zero, overlap, zero), choose(overlap > zero, one, zero)};
  const T u = 0.5 * dt * abs(normal_speed);
  // The partial cases divide by u; where u = 0 they are not chosen.
  const T partial_overlap = (overlap + u) * (overlap + u) / (4.0 * u);
  const T w = 0.5 + 0.5 * overlap / u;
  const T partial_weight = choose(w < zero, zero, choose(w > one, one, w));
  return {choose(overlap >= u, overlap, choose(overlap <= -u, zero, partial_overlap)),
          choose(overlap >= u, one, choose(overlap <= -u, zero, partial_weight))};
}

}  // namespace nvs::dem
