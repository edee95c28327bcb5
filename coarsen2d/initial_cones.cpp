#include "coarsen2d/initial_cones.hpp"

#include "common/error.hpp"
#include "common/random_streams.hpp"

#include <cmath>

namespace nvs::coarsen2d {

namespace {

constexpr double gap_low = 0.5, gap_high = 1.5;       // in units of the mean spacing (thesis)
constexpr double height_spread = 0.05;                // +- this times the mean spacing (thesis)
constexpr double base_reach = 2.0;                    // cone radius of the base height, in mean spacings
constexpr double min_separation = 0.35;               // random layout, in mean spacings
constexpr int max_draws_per_heap = 100000;
constexpr int max_grid_draws = 1000;

// True if some apex lies on or under another cone (then it has no cell: it is not a heap).
bool any_hidden(const std::vector<Cone>& cones, double tan_alpha) {
  for (const Cone& a : cones) {
    for (const Cone& b : cones) {
      if (&a != &b && b.h - tan_alpha * std::hypot(a.x - b.x, a.y - b.y) >= a.h) return true;
    }
  }
  return false;
}

// Positions of n apexes along [0, L]: gaps uniform in (gap_low, gap_high), the end gaps halved,
// rescaled to sum to L.
std::vector<double> perturbed_row(int n, double L, std::mt19937_64& stream) {
  std::vector<double> gaps(static_cast<std::size_t>(n));
  double total = 0.0;
  for (double& g : gaps) {
    g = gap_low + (gap_high - gap_low) * uniform_open01(stream);
    total += g;
  }
  std::vector<double> x(static_cast<std::size_t>(n));
  double edge = 0.0;
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    x[k] = (edge + 0.5 * gaps[k]) * L / total;
    edge += gaps[k];
  }
  return x;
}

}  // namespace

Layout parse_layout(std::string_view text, std::string_view option) {
  if (text == "grid") return Layout::grid;
  if (text == "random") return Layout::random;
  throw InputError(std::string(option) + " = " + std::string(text) + ": must be grid or random");
}

std::string to_string(Layout layout) { return layout == Layout::grid ? "grid" : "random"; }

std::vector<Cone> initial_cones(int heaps, Layout layout, std::uint64_t seed, std::uint64_t realisation,
                                const ConeModel& model) {
  if (heaps < 1) throw InputError("--heaps = " + std::to_string(heaps) + ": need at least 1 heap");
  std::mt19937_64 stream = realisation_stream(seed, realisation);
  const double spacing = model.L / std::sqrt(static_cast<double>(heaps));
  const double h0 = base_reach * model.tan_alpha * spacing;
  auto height = [&] { return h0 + height_spread * spacing * (2.0 * uniform_open01(stream) - 1.0); };
  std::vector<Cone> cones;
  if (layout == Layout::grid) {
    const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(heaps))));
    if (n * n != heaps) {
      throw InputError("--heaps = " + std::to_string(heaps) + ": the grid layout needs a perfect square (49, 100, 400, ...)");
    }
    // Rows and columns are perturbed independently, so two diagonal neighbours can come close
    // enough for one to start hidden under the other (from N0 ~ 400 on); such a draw is rejected
    // and the next one from the same stream taken (documented in docs/coarsen2d.md).
    for (int draw = 0; draw < max_grid_draws; ++draw) {
      std::vector<std::vector<double>> rows, columns;
      for (int j = 0; j < n; ++j) rows.push_back(perturbed_row(n, model.L, stream));
      for (int i = 0; i < n; ++i) columns.push_back(perturbed_row(n, model.L, stream));
      cones.clear();
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          cones.push_back({rows[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)],
                           columns[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)], height()});
        }
      }
      if (!any_hidden(cones, model.tan_alpha)) return cones;
    }
    throw InputError("--heaps = " + std::to_string(heaps) + ": " + std::to_string(max_grid_draws) +
                     " draws of the perturbed grid all started with a cone hidden under a neighbour");
  }
  const double min_distance = min_separation * spacing;
  for (int k = 0; k < heaps; ++k) {
    for (int draw = 0;; ++draw) {
      if (draw >= max_draws_per_heap) {
        throw InputError("--heaps = " + std::to_string(heaps) + ": could not place the random apexes " +
                         std::to_string(min_separation) + " mean spacings apart");
      }
      const double x = model.L * uniform_open01(stream), y = model.L * uniform_open01(stream);
      bool clear = true;
      for (const Cone& c : cones) clear = clear && std::hypot(c.x - x, c.y - y) >= min_distance;
      if (clear) {
        cones.push_back({x, y, 0.0});
        break;
      }
    }
  }
  for (Cone& c : cones) c.h = height();
  return cones;
}

}  // namespace nvs::coarsen2d
