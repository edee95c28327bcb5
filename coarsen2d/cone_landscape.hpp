// The 2D heap landscape of thesis section 4.8 (docs/design.md section 5.1): heaps are cones of equal
// slope tan(alpha), apex (x_i, y_i), height h_i, surface z_i(p) = h_i - tan(alpha) |p - c_i|, in the
// box [0, L]^2 with reflecting walls (the box edge cuts the cells) or periodic images. The landscape
// is the upper envelope; a cone's weight w_i = h_i / tan(alpha) is its base radius.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

namespace nvs::coarsen2d {

enum class BoxBoundary { walls, periodic };

BoxBoundary parse_box_boundary(std::string_view text, std::string_view option);
std::string to_string(BoxBoundary bc);

inline const double default_tan_alpha = std::tan(18.5 * std::numbers::pi / 180.0);

struct ConeModel {
  double L = 1.0;                      // box side
  double tan_alpha = default_tan_alpha;  // slope of every cone (18.5 degrees, the thesis's heap angle)
  double C = 1.0;                      // mobility constant of eq. 4.8-4.9
  BoxBoundary bc = BoxBoundary::walls;
};

struct Cone {
  double x = 0.0, y = 0.0, h = 0.0;
};

// A coordinate of an apex in the box: clamped to [0, L] between walls (an apex reaches a wall and
// stays on it), wrapped into [0, L) in a periodic box.
double into_box(double coordinate, const ConeModel& model);

// The separation b - a of two apexes along one axis: the nearest periodic image's in a periodic box.
double separation(double a, double b, const ConeModel& model);

// InputError naming the value (and `where`, e.g. file:line) unless L, tan(alpha) and C are positive
// and finite, every apex lies in the box, every height is positive and at most 1e100, and no two
// apexes coincide.
void validate_model(const ConeModel& model, std::string_view where);
void validate_cones(const std::vector<Cone>& cones, const ConeModel& model, std::string_view where,
                    const std::vector<int>& line_numbers = {});

}  // namespace nvs::coarsen2d
