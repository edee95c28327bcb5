// The static angle of repose of a poured pile (thesis section 3.4: 22.7 degrees for the chapter 3
// beads): the poured_pile scene is run to rest, the heap's surface height is taken in 1 mm wide
// columns across the box (the top of the highest bead in each), and straight lines are fitted by
// least squares (GSL) to each flank where the surface lies between 20 % and 80 % of the peak height.
// The angle is the mean of the two flanks' slopes, each arctan |slope|.
#pragma once

#include "dem_reference/particles.hpp"

#include <filesystem>

namespace nvs::validation {

struct ReposeResult {
  double angle_deg = 0.0, left_deg = 0.0, right_deg = 0.0;
  double peak_height_m = 0.0;
  int left_columns = 0, right_columns = 0;
  double kinetic_energy_end = 0.0;  // J: how close to rest the pile is
  std::size_t particles = 0;
  long long steps = 0;
  double wall_time_s = 0.0;
  double max_overlap_fraction = 0.0;
};

// The surface analysis alone, for a pile in a box along x.
ReposeResult heap_flank_angles(const dem::Particles& particles, double x_min, double x_max);

ReposeResult validate_repose(const std::filesystem::path& scene, unsigned threads);

}  // namespace nvs::validation
