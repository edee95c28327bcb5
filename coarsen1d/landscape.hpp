// The 1D heap landscape of thesis section 4.4-4.6 in slope form: heap i (0-based, left to right)
// has left slope length l_i and right slope length r_i, all slopes at the same angle alpha. With
// reflecting walls an end heap whose outer slope has reached zero is a wall heap: its apex sits on
// the wall, it is its own mirror image, and it no longer moves (docs/design.md section 4.3).
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace nvs::coarsen1d {

enum class Boundary { periodic, walls };

inline constexpr double thesis_alpha_degrees = 18.5;  // section 4.4, measured slope angle

struct ModelParams {
  double C = 1.0;  // eq. 4.1 mobility constant [m^2/s]; dimensionless runs use C = 1, L = 1
  Boundary boundary = Boundary::periodic;
  double tan_alpha = std::tan(thesis_alpha_degrees * std::numbers::pi / 180.0);
};

struct Landscape {
  std::vector<double> l;  // left slope lengths
  std::vector<double> r;  // right slope lengths
  bool left_wall_heap = false;   // walls only: heap 0 has its apex on the left wall (l_0 = 0)
  bool right_wall_heap = false;  // walls only: heap N-1 has its apex on the right wall (r_{N-1} = 0)

  std::size_t size() const { return l.size(); }
  double total_length() const;
};

// Peaks (x_i, z_i) and valleys xv_i reconstructed from the slope lengths: the first valley (the left
// wall, or on the ring the valley left of heap 0) is at x = 0, z = 0; valley i lies right of heap i.
struct Profile {
  std::vector<double> peak_x, peak_z, valley_x, valley_z;
};
Profile reconstruct_profile(const Landscape& landscape, double tan_alpha);

// Checks lengths positive, finite and in [1e-100, 1e100] and, on the ring, sum l = sum r (the
// landscape must close); throws InputError naming `source` and the offending heap or the two sums.
void validate_landscape(const Landscape& landscape, Boundary boundary, const std::string& source);

std::string to_string(Boundary boundary);
Boundary parse_boundary(const std::string& text, const std::string& source);

}  // namespace nvs::coarsen1d
