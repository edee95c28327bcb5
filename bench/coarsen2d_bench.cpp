// Benchmarks of the 2D cone model (issue 3; not a test): the cost of one right-hand side against N
// (the cells from the last right-hand side's neighbours, certified, and their integrals, the
// factorisation of dM/dh and the two sparse solves of the index-reduced dynamics), the cells alone,
// both ways (with CGAL's Apollonius graph, and certified from the neighbours: consecutive right-hand
// sides nearly always have the same ones), and the wall time of whole realisations from N0 = 49 (the
// thesis's grid) with each height method and from N0 = 400 (random). Timings repeat their work until
// min_seconds have passed. Prints a table on stdout; bench/coarsen2d_bench.sh adds the ensembles.
#include "coarsen2d/cell_integrals.hpp"
#include "coarsen2d/cone_dynamics.hpp"
#include "coarsen2d/initial_cones.hpp"
#include "coarsen2d/volume_constraint.hpp"
#include "common/gsl_errors.hpp"
#include "timing.hpp"

#include <cstdio>
#include <string>
#include <functional>

namespace {

constexpr double min_seconds = 1.0;

double seconds_per_call(const std::function<void()>& work) { return nvs::bench::seconds_per_call(work, min_seconds); }

using nvs::bench::sink;

}  // namespace

int main() {
  using namespace nvs::coarsen2d;
  nvs::switch_off_gsl_error_handler();  // as nvs's main: a GSL failure is a SolverError (common/gsl_errors.hpp)
  const ConeModel model;
  std::printf("%-8s %18s %18s %16s %14s\n", "N", "cells, graph (s)", "cells, near (s)", "RHS (s)", "RHS / N (us)");
  for (const int n : {49, 100, 400, 1600}) {
    const std::vector<Cone> cones = initial_cones(n, Layout::random, 1, 0, model);
    std::vector<double> materials;
    std::vector<std::vector<int>> neighbours;
    for (const CellIntegrals& c : cone_cells(cones, model)) {
      materials.push_back(c.material * (1.0 + 1e-8));
      neighbours.push_back(c.neighbours);
    }
    const std::vector<double> velocities(2 * cones.size(), 1.0);
    const double graph_time = seconds_per_call([&] { sink = sink + cone_cells(cones, model)[0].area; });
    const double near_time = seconds_per_call([&] { sink = sink + cone_cells_near(cones, neighbours, model)[0].area; });
    const double rhs_time = seconds_per_call([&] {
      const std::vector<CellIntegrals> cells = cone_cells_near(cones, neighbours, model);
      const ConstraintLinearisation linearisation(cells);
      sink = sink + linearisation.height_correction(materials)[0] + linearisation.height_rates(velocities)[0];
    });
    std::printf("%-8d %18.4g %18.4g %16.4g %14.4g\n", n, graph_time, near_time, rhs_time, 1e6 * rhs_time / n);
  }
  std::printf("\n%-40s %10s %8s %10s %10s\n", "realisation, rtol 1e-8", "seconds", "steps", "RHS", "Newton");
  auto realisation = [&](int n, Layout layout, HeightMethod method, std::uint64_t seed) {
    RunOptions options;
    options.heights = method;
    const RunResult r = simulate_cones(initial_cones(n, layout, seed, 0, model), model, options);
    const std::string label = "N0 = " + std::to_string(n) + (layout == Layout::grid ? " grid, " : " random, ") + to_string(method) +
                              ", seed " + std::to_string(seed);
    std::printf("%-40s %10.3g %8lld %10lld %10lld\n", label.c_str(), r.wall_time_s, r.steps, r.rhs_evaluations, r.newton_iterations);
  };
  for (const HeightMethod method : {HeightMethod::index_reduced, HeightMethod::newton}) {
    for (const std::uint64_t seed : {1, 2, 3}) realisation(49, Layout::grid, method, seed);
  }
  realisation(400, Layout::random, HeightMethod::index_reduced, 1);
  return 0;
}
