// Benchmarks of plate mechanics and Chladni theory (issue 4; not a test): time per deflection
// evaluation at tolerance 1e-12 (plate, stressed plate and membrane, at the centre and off it),
// per evaluation of the averaged field (closed form, and the numerical cycle average that checks it),
// and for the 15 x 15 prediction of thesis Fig. 6.5 (averaged and full equations, 1 and 2 threads).
// Each timing repeats its work until at least min_seconds have passed. Prints a table on stdout.
#include "chladni_theory/averaged_acceleration.hpp"
#include "chladni_theory/trajectory_prediction.hpp"
#include "common/gsl_errors.hpp"
#include "plate_mechanics/deflection.hpp"
#include "timing.hpp"

#include <cstdio>
#include <functional>
#include <string>

namespace {

constexpr double min_seconds = 0.5;

double seconds_per_call(const std::function<void()>& work) { return nvs::bench::seconds_per_call(work, min_seconds); }

using nvs::bench::sink;

}  // namespace

int main() {
  using namespace nvs;
  switch_off_gsl_error_handler();  // as nvs's main: a GSL failure is a SolverError (common/gsl_errors.hpp)
  std::printf("%-52s %14s %12s\n", "case", "s per call", "terms");
  struct Case {
    const char* name;
    plate::StaticLoadCase load;
    double x, y;
  };
  const Case cases[] = {
      {"deflection 1e-12: plate, centre", {1.0, 1.0, 1.0, 0.0, 1.0}, 0.5, 0.5},
      {"deflection 1e-12: plate, (0.3, 0.71)", {1.0, 1.0, 1.0, 0.0, 1.0}, 0.3, 0.71},
      {"deflection 1e-12: stressed plate T/D = 100, centre", {1.0, 1.0, 1.0, 100.0, 1.0}, 0.5, 0.5},
      {"deflection 1e-12: membrane, centre", {1.0, 1.0, 0.0, 1.0, 1.0}, 0.5, 0.5},
      {"deflection 1e-12: membrane, (0.3, 0.71)", {1.0, 1.0, 0.0, 1.0, 1.0}, 0.3, 0.71},
  };
  for (const auto& c : cases) {
    long long terms = 0;
    const double s = seconds_per_call([&] {
      const auto d = plate::series_deflection(c.load, c.x, c.y, 1e-12);
      terms = d.terms;
      sink = sink + d.w;
    });
    std::printf("%-52s %14.4g %12lld\n", c.name, s, terms);
  }

  const chladni::PlateMode mode;  // 2x2, 0.62 m, 50 Hz, Gamma = 0.91
  double x = 0.3;
  std::printf("%-52s %14.4g\n", "averaged field, closed form (eq. 6.6)", seconds_per_call([&] {
                x = x < 0.6 ? x + 1e-4 : 0.3;
                sink = sink + chladni::averaged_acceleration(mode, x, 0.4).ax;
              }));
  std::printf("%-52s %14.4g\n", "averaged field, numerical cycle average (1e-10)", seconds_per_call([&] {
                x = x < 0.6 ? x + 1e-4 : 0.3;
                sink = sink + chladni::numerically_averaged_acceleration(mode, x, 0.4, 1e-10).value.ax;
              }));

  const auto starts = chladni::grid_start_points(mode, 15, true);
  for (auto method : {chladni::PredictMethod::averaged, chladni::PredictMethod::full}) {
    for (unsigned threads : {1u, 2u}) {
      chladni::PredictOptions options;
      options.method = method;
      options.threads = threads;
      const std::string name = "15 x 15 prediction, 5 s, " + chladni::to_string(method) + ", rtol 1e-10, " +
                               std::to_string(threads) + " thread" + (threads > 1 ? "s" : "");
      std::printf("%-52s %14.4g\n", name.c_str(), seconds_per_call([&] {
                    sink = sink + chladni::predict_positions(mode, starts, options).positions[0].x;
                  }));
    }
  }
  return 0;
}
