// The static angle of repose of a poured pile (thesis section 3.4: 22.7 degrees for the chapter 3
// beads): the poured_pile scene is run to rest, the heap's surface height is taken in 1 mm wide
// columns across the box (the top of the highest bead in each), and straight lines are fitted by
// least squares (GSL) to each flank where the surface lies between 20 % and 80 % of the peak height.
// The angle is the mean of the two flanks' slopes, each arctan |slope|. A slumped or poured heap is
// chaotic (a change in the rounding moves it by degrees), so the angle is measured over several
// realisations, the fill's seed and the seeds after it, as a mean with its standard error.
#pragma once

#include "dem_reference/particles.hpp"

#include <filesystem>
#include <vector>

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

// One realisation per seed: the scene's fill seed s, then s + 1, ... (seeds > 1 needs a [fill]).
struct ReposeEnsemble {
  std::vector<ReposeResult> runs;
  int heaps = 0;                      // runs whose two flanks could be fitted
  double mean_deg = 0.0;              // of their angles (NaN when none)
  double standard_error_deg = 0.0;    // of that mean (NaN for fewer than two heaps)
  double wall_time_s = 0.0;
};
ReposeEnsemble validate_repose(const std::filesystem::path& scene, unsigned threads, int seeds = 1);

}  // namespace nvs::validation
