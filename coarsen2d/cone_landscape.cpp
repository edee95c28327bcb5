#include "coarsen2d/cone_landscape.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"
#include "common/validation.hpp"

#include <algorithm>
#include <map>
#include <utility>

namespace nvs::coarsen2d {

namespace {

// CGAL's Apollonius graph squares the weights h / tan(alpha): past about 1e154 that overflows, and
// an infinite weight sent its exact predicates into a loop that never ended (h = 1e308). The model
// is scale-free (heights in units of the box), so a landscape above this is rescaled.
constexpr double highest_cone = 1e100;

}  // namespace

BoxBoundary parse_box_boundary(std::string_view text, std::string_view option) {
  if (text == "walls") return BoxBoundary::walls;
  if (text == "periodic") return BoxBoundary::periodic;
  throw InputError(std::string(option) + " = " + std::string(text) + ": must be walls or periodic");
}

std::string to_string(BoxBoundary bc) { return bc == BoxBoundary::walls ? "walls" : "periodic"; }

double into_box(double coordinate, const ConeModel& model) {
  if (model.bc == BoxBoundary::walls) return std::clamp(coordinate, 0.0, model.L);
  const double wrapped = coordinate - model.L * std::floor(coordinate / model.L);
  return wrapped < model.L ? wrapped : 0.0;
}

double separation(double a, double b, const ConeModel& model) {
  const double d = b - a;
  return model.bc == BoxBoundary::walls ? d : d - model.L * std::round(d / model.L);
}

void validate_model(const ConeModel& model, std::string_view where) {
  const std::string w = where.empty() ? "" : std::string(where) + ": ";
  require_positive_finite(model.L, w + "--box");
  require_positive_finite(model.tan_alpha, w + "--tan-alpha");
  require_positive_finite(model.C, w + "--C");
}

void validate_cones(const std::vector<Cone>& cones, const ConeModel& model, std::string_view where,
                    const std::vector<int>& line_numbers) {
  if (cones.empty()) throw InputError(std::string(where) + ": no heaps");
  auto place = [&](std::size_t i) {
    return std::string(where) + (line_numbers.empty() ? " heap " + std::to_string(i) : ":" + std::to_string(line_numbers[i]));
  };
  std::map<std::pair<double, double>, std::size_t> seen;
  for (std::size_t i = 0; i < cones.size(); ++i) {
    const Cone& c = cones[i];
    if (!(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.h))) {
      throw InputError(place(i) + ": x, y, h = " + format_double(c.x) + ", " + format_double(c.y) + ", " +
                       format_double(c.h) + ": must be finite");
    }
    if (c.x < 0.0 || c.x > model.L || c.y < 0.0 || c.y > model.L) {
      throw InputError(place(i) + ": apex (" + format_double(c.x) + ", " + format_double(c.y) +
                       ") lies outside the box [0, " + format_double(model.L) + "]^2");
    }
    if (c.h <= 0.0) throw InputError(place(i) + ": h = " + format_double(c.h) + ": heights must be positive");
    if (c.h > highest_cone) {
      throw InputError(place(i) + ": h = " + format_double(c.h) + ": heights must be at most 1e100 (rescale the landscape)");
    }
    const auto [it, inserted] = seen.emplace(std::pair{c.x, c.y}, i);
    if (!inserted) {
      throw InputError(place(i) + ": apex (" + format_double(c.x) + ", " + format_double(c.y) +
                       ") duplicates that of " + place(it->second));
    }
  }
}

}  // namespace nvs::coarsen2d
