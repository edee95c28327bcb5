// The top surface of a quasi-2D granular bed along x and the heaps on it (thesis chapter 3, the
// Faraday heap; section 3.4, the angle of repose). The surface is the height of the highest bead
// top in each column of a given width across the box that belongs to the bed: going up from the
// column's lowest bead, a bead whose bottom lies more than the largest bead diameter above the
// tops below it is airborne, and it and all above it are left out (in vacuum a shaken bed throws
// beads millimetres up, which made every column's highest bead a heap of its own). A heap is a maximum of that profile that
// stands out by at least `prominence` from the lowest point between it and the nearest higher
// maximum (or the wall) on either side: a topographic prominence, so the bumps of a flat bed's
// roughness are not heaps. Each flank of a heap, from its foot (the lowest point on that side,
// before the next heap or the wall) to the peak, is fitted with a straight line by least squares
// (GSL) where the surface lies between 20 % and 80 % of the way up and at least `wall_margin` from
// the walls; the flank's angle is arctan |slope|, the heap's the mean of its fitted flanks.
// The roughness is the RMS of the profile about its mean.
#pragma once

#include "dem_reference/particles.hpp"

#include <vector>

namespace nvs::validation {

// Columns of `column_width` from x_min (the last may end beyond x_max): the highest z + r of the
// bed's particles whose centre lies in each (those beyond the ends count in the end columns; the
// airborne ones above a gap of more than the largest diameter do not); 0 where there are none.
std::vector<double> surface_heights(const dem::Particles& particles, double x_min, double x_max, double column_width);
// The same for n particles given by their centres' x and z and their radii.
std::vector<double> surface_heights(std::size_t n, const double* x, const double* z, const double* radius, double x_min, double x_max,
                                    double column_width);

// arctan |slope| in degrees of the least-squares line through (x, h); NaN for fewer than 2 points.
double flank_angle_deg(const std::vector<double>& x, const std::vector<double>& h);

struct HeapCriteria {
  double prominence = 2e-3;   // m: a heap stands out at least this much
  double wall_margin = 5e-3;  // m: flank fits keep this far from the walls
  int fewest_flank_columns = 3;
};

struct Heap {
  double peak_x = 0.0, peak_height = 0.0;  // m
  double prominence = 0.0;                 // m
  double left_deg, right_deg, angle_deg;   // NaN where a flank could not be fitted
  int left_columns = 0, right_columns = 0;
};

struct BedSurface {
  std::vector<Heap> heaps;  // in order along x
  double roughness_m = 0.0;
  double mean_height_m = 0.0;
};

BedSurface find_heaps(const std::vector<double>& top, double x_min, double column_width, const HeapCriteria& criteria);

}  // namespace nvs::validation
