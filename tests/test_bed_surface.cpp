// The bed surface of validation/bed_surface.hpp on constructed beds whose heaps, slopes and
// roughness are known: two heaps of set flank angles on a floor layer, a flat bed with bumps
// smaller than the prominence, and a profile whose RMS is computed by hand.
#include "validation/bed_surface.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

using nvs::dem::Particles;
namespace validation = nvs::validation;

namespace {

double tan_deg(double a) { return std::tan(a * std::numbers::pi / 180.0); }

// Beads at random x along [0, width], each topped at surface(x) (one at the top, one below).
template <class Surface>
Particles bed_under(const Surface& surface, double width, int beads, unsigned seed) {
  constexpr double radius = 0.25e-3;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> along(0.0, width);
  Particles p;
  for (int k = 0; k < beads; ++k) {
    const double x = along(rng), top = surface(x);
    p.add({x, 1e-3, top - radius}, {}, {}, radius, 2500.0);
    p.add({x, 1e-3, 0.5 * (top - radius)}, {}, {}, radius, 2500.0);
  }
  return p;
}

}  // namespace

TEST_CASE("bed surface: two heaps on a floor layer, their peaks and flank angles", "[validation][surface]") {
  // A 100 mm box, a 3 mm layer, heaps at 30 mm (flanks 15 and 20 degrees, 8 mm over the layer) and
  // at 72 mm (18 and 18 degrees, 6 mm); they meet at a saddle above the layer.
  constexpr double layer = 3e-3;
  auto heap = [](double x, double peak_x, double peak_h, double left, double right) {
    return peak_h - (x < peak_x ? tan_deg(left) * (peak_x - x) : tan_deg(right) * (x - peak_x));
  };
  auto surface = [&](double x) {
    return layer + std::max({0.0, heap(x, 0.030, 8e-3, 15.0, 20.0), heap(x, 0.072, 6e-3, 18.0, 18.0)});
  };
  const Particles p = bed_under(surface, 0.1, 20000, 3);
  const auto top = validation::surface_heights(p, 0.0, 0.1, 0.5e-3);
  REQUIRE(top.size() == 200);
  const auto s = validation::find_heaps(top, 0.0, 0.5e-3, {});
  REQUIRE(s.heaps.size() == 2);
  CHECK(s.heaps[0].peak_x == Approx(0.030).margin(0.5e-3));
  CHECK(s.heaps[0].peak_height == Approx(layer + 8e-3).margin(0.1e-3));
  CHECK(s.heaps[0].left_deg == Approx(15.0).margin(0.5));
  CHECK(s.heaps[0].right_deg == Approx(20.0).margin(0.5));
  CHECK(s.heaps[0].angle_deg == Approx(17.5).margin(0.5));
  CHECK(s.heaps[1].peak_x == Approx(0.072).margin(0.5e-3));
  CHECK(s.heaps[1].left_deg == Approx(18.0).margin(0.5));
  CHECK(s.heaps[1].right_deg == Approx(18.0).margin(0.5));
  CHECK(s.heaps[1].left_columns >= 10);
}

TEST_CASE("bed surface: a flat bed's bumps are no heaps, and its roughness is their RMS", "[validation][surface]") {
  // A 10 mm bed with a bump of 1 mm (under the 2 mm prominence) every 10 mm.
  auto surface = [](double x) { return 10e-3 + 1e-3 * std::pow(std::sin(std::numbers::pi * x / 0.01), 2); };
  const Particles p = bed_under(surface, 0.1, 20000, 4);
  const auto top = validation::surface_heights(p, 0.0, 0.1, 1e-3);
  const auto s = validation::find_heaps(top, 0.0, 1e-3, {});
  CHECK(s.heaps.empty());
  double mean = 0.0, square = 0.0;
  for (double h : top) mean += h / static_cast<double>(top.size());
  for (double h : top) square += (h - mean) * (h - mean) / static_cast<double>(top.size());
  CHECK(s.mean_height_m == Approx(mean).epsilon(1e-12));
  CHECK(s.roughness_m == Approx(std::sqrt(square)).epsilon(1e-12));
  // sin^2 about its mean 1/2 has RMS 1/sqrt(8) of its amplitude.
  CHECK(s.roughness_m == Approx(1e-3 / std::sqrt(8.0)).epsilon(0.05));
  // With a looser criterion the bumps count: ten of them, one per period.
  validation::HeapCriteria loose;
  loose.prominence = 0.5e-3;
  CHECK(validation::find_heaps(top, 0.0, 1e-3, loose).heaps.size() >= 9);
}
