// Prescribed sinusoidal motion of a boundary, r(t) = r0 + A sin(omega t + phase) (thesis chapters 3
// and 6: vibrated boxes and plates). A zero amplitude is a fixed boundary.
#pragma once

#include "dem_reference/vec3.hpp"

#include <cmath>

namespace nvs::dem {

struct SinusoidalMotion {
  Vec3 amplitude;      // m
  double omega = 0.0;  // rad/s
  double phase = 0.0;  // rad

  Vec3 displacement(double t) const { return std::sin(omega * t + phase) * amplitude; }
  Vec3 velocity(double t) const { return omega * std::cos(omega * t + phase) * amplitude; }
  Vec3 acceleration(double t) const { return -omega * omega * std::sin(omega * t + phase) * amplitude; }
};

}  // namespace nvs::dem
