// Where beads gather on a resonating plate (thesis chapter 6): the share of the beads on the plate
// near its nodal lines and near its anti-nodes, judged by the mode shape phi = sin(k pi x / Lx)
// sin(l pi y / Ly) at each bead: near nodal lines when |phi| < 0.2, near anti-nodes when
// |phi| > 0.8. Beads spread uniformly give the shares of the plate's area with those properties
// (uniform_plate_pattern), the reference a pattern is compared with.
#pragma once

#include "dem_reference/flexible_plate.hpp"
#include "dem_reference/particles.hpp"

namespace nvs::dem {

inline constexpr double nodal_threshold = 0.2;
inline constexpr double antinodal_threshold = 0.8;

struct PlatePatternShares {
  double near_nodal_lines = 0.0;
  double near_antinodes = 0.0;
  std::size_t on_plate = 0;
};

PlatePatternShares plate_pattern(const FlexiblePlate& plate, const Particles& particles);

// The area shares, by the midpoint rule on a 1000 x 1000 grid of the plate (independent of k, l).
PlatePatternShares uniform_plate_pattern();

}  // namespace nvs::dem
