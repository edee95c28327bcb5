#include "dem_reference/plate_pattern.hpp"

#include <cmath>
#include <numbers>

namespace nvs::dem {

namespace {

constexpr int uniform_grid = 1000;

void count(double phi, PlatePatternShares& s) {
  if (std::abs(phi) < nodal_threshold) s.near_nodal_lines += 1.0;
  if (std::abs(phi) > antinodal_threshold) s.near_antinodes += 1.0;
  ++s.on_plate;
}

void normalise(PlatePatternShares& s) {
  if (s.on_plate == 0) return;
  s.near_nodal_lines /= static_cast<double>(s.on_plate);
  s.near_antinodes /= static_cast<double>(s.on_plate);
}

}  // namespace

PlatePatternShares plate_pattern(const FlexiblePlate& plate, const Particles& p) {
  constexpr double pi = std::numbers::pi;
  PlatePatternShares s;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!plate.covers(p.x[i], p.y[i])) continue;
    count(std::sin(plate.k * pi * p.x[i] / plate.Lx) * std::sin(plate.l * pi * p.y[i] / plate.Ly), s);
  }
  normalise(s);
  return s;
}

PlatePatternShares uniform_plate_pattern() {
  constexpr double pi = std::numbers::pi;
  PlatePatternShares s;
  for (int i = 0; i < uniform_grid; ++i) {
    for (int j = 0; j < uniform_grid; ++j) {
      count(std::sin(pi * (i + 0.5) / uniform_grid) * std::sin(pi * (j + 0.5) / uniform_grid), s);
    }
  }
  normalise(s);
  return s;
}

}  // namespace nvs::dem
