// Benchmarks of the 2D cone model (issue 3; not a test): the cost of one right-hand side against N
// (the cells with CGAL's Apollonius graph and their integrals, the factorisation of dM/dh and the
// two sparse solves of the index-reduced dynamics), the cells alone, and the wall time of whole
// realisations from N0 = 49 (the thesis's grid) with each height method. Timings repeat their work
// until min_seconds have passed. Prints a table on stdout; bench/coarsen2d_bench.sh adds the ensembles.
#include "coarsen2d/cell_integrals.hpp"
#include "coarsen2d/cone_dynamics.hpp"
#include "coarsen2d/initial_cones.hpp"
#include "coarsen2d/volume_constraint.hpp"
#include "timing.hpp"

#include <cstdio>
#include <functional>

namespace {

constexpr double min_seconds = 1.0;

double seconds_per_call(const std::function<void()>& work) { return nvs::bench::seconds_per_call(work, min_seconds); }

using nvs::bench::sink;

}  // namespace

int main() {
  using namespace nvs::coarsen2d;
  const ConeModel model;
  std::printf("%-8s %16s %16s %14s\n", "N", "cells (s)", "RHS (s)", "RHS / N (us)");
  for (const int n : {49, 100, 400, 1600}) {
    const std::vector<Cone> cones = initial_cones(n, Layout::random, 1, 0, model);
    std::vector<double> materials;
    for (const CellIntegrals& c : cone_cells(cones, model)) materials.push_back(c.material * (1.0 + 1e-8));
    const std::vector<double> velocities(2 * cones.size(), 1.0);
    const double cells_time = seconds_per_call([&] { sink = sink + cone_cells(cones, model)[0].area; });
    const double rhs_time = seconds_per_call([&] {
      const std::vector<CellIntegrals> cells = cone_cells(cones, model);
      const ConstraintLinearisation linearisation(cells);
      sink = sink + linearisation.height_correction(materials)[0] + linearisation.height_rates(velocities)[0];
    });
    std::printf("%-8d %16.4g %16.4g %14.4g\n", n, cells_time, rhs_time, 1e6 * rhs_time / n);
  }
  std::printf("\n%-40s %10s %8s %10s %10s\n", "realisation N0 = 49 (grid), rtol 1e-8", "seconds", "steps", "RHS", "Newton");
  for (const HeightMethod method : {HeightMethod::index_reduced, HeightMethod::newton}) {
    for (const std::uint64_t seed : {1, 2, 3}) {
      RunOptions options;
      options.heights = method;
      const RunResult r = simulate_cones(initial_cones(49, Layout::grid, seed, 0, model), model, options);
      std::printf("%-40s %10.3g %8lld %10lld %10lld\n", (to_string(method) + ", seed " + std::to_string(seed)).c_str(),
                  r.wall_time_s, r.steps, r.rhs_evaluations, r.newton_iterations);
    }
  }
  return 0;
}
