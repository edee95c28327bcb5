// deflection_work_precision (work_precision.hpp): the deflection series' error against its cost.
#include "plate_mechanics/work_precision.hpp"

#include "plate_mechanics/deflection.hpp"

#include <chrono>
#include <cmath>

namespace nvs::plate {

namespace {

constexpr double reference_tol = 1e-15;
constexpr double min_timing_s = 0.02;  // repeat each evaluation until this much time has passed
constexpr int loosest_exponent = 2, tightest_exponent = 14;

struct Case {
  std::string name;
  StaticLoadCase load;
  double x, y;
};

}  // namespace

std::vector<DeflectionPrecisionRow> deflection_work_precision() {
  const std::vector<Case> cases{
      {"plate-centre", {1.0, 1.0, 1.0, 0.0, 1.0}, 0.5, 0.5},
      {"plate-offcentre", {1.0, 1.0, 1.0, 0.0, 1.0}, 0.3, 0.71},
      {"stressed-plate-centre", {1.0, 1.0, 1.0, 100.0, 1.0}, 0.5, 0.5},
      {"membrane-centre", {1.0, 1.0, 0.0, 1.0, 1.0}, 0.5, 0.5},
      {"membrane-offcentre", {1.0, 1.0, 0.0, 1.0, 1.0}, 0.3, 0.71},
  };
  std::vector<DeflectionPrecisionRow> rows;
  for (const auto& c : cases) {
    const SeriesDeflection reference = series_deflection(c.load, c.x, c.y, reference_tol);
    for (int e = loosest_exponent; e <= tightest_exponent; ++e) {
      const double tol = std::pow(10.0, -e);
      SeriesDeflection d;
      int repeats = 0;
      const auto t0 = std::chrono::steady_clock::now();
      double elapsed = 0.0;
      do {
        d = series_deflection(c.load, c.x, c.y, tol);
        ++repeats;
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      } while (elapsed < min_timing_s);
      rows.push_back({c.name, tol, d.w, d.error_estimate, std::abs(d.w - reference.w), reference.error_estimate, d.terms,
                      elapsed / repeats});
    }
  }
  return rows;
}

}  // namespace nvs::plate
