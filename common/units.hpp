// Physical constants shared by every module, in SI units (docs/design.md section 3.1).
#pragma once

namespace nvs {

// Gravitational acceleration (m/s^2). The thesis's numbers (Gamma = a omega^2 / g, B of eq. 5.3,
// the plate amplitudes of chapter 6) are quoted with g = 9.81, so the project uses that value.
inline constexpr double gravity_acceleration = 9.81;

}  // namespace nvs
