// The gas pressure correction's two linear solvers against each other (not a test): the time of
// the whole Newton pressure solve per gas step (gas_solver.hpp's pressure_seconds: Jacobian,
// factorisation or ICCG set-up, and the corrections) with LinearSolver::cholesky and ::iccg, on
// grids one cell thick and on 3D grids, and which one `automatic` picks. Each grid holds air in
// closed no-slip walls under gravity, with a porous slab in its lower half (eps = 0.45 and a drag
// coefficient beta = 1e4 kg/(m^3 s), about the Faraday box's packed bed) so that the Newton
// iteration takes the two corrections it takes with particles; cells of 1.25 mm and gas steps of
// 9e-5 s, the Faraday box's. Steps repeat until min_seconds have passed (after one step to start).
// Prints a table on stdout.
#include "dem_reference/gas/gas_solver.hpp"

#include <array>
#include <cstdio>

namespace {

namespace gas = nvs::dem::gas;

constexpr double min_seconds = 0.5;
constexpr double cell = 1.25e-3;             // m
constexpr double gas_step = 9e-5;            // s
constexpr double slab_porosity = 0.45;
constexpr double slab_drag = 1e4;            // kg / (m^3 s)

struct Timing {
  double pressure_ms = 0.0;
  double newton_per_step = 0.0, cg_per_step = 0.0;
};

Timing time_pressure(const std::array<int, 3>& cells, gas::LinearSolver solver) {
  gas::GridShape grid;
  grid.cells = cells;
  grid.spacing = {cell, cell, cell};
  gas::PressureSolveSettings settings;
  settings.linear_solver = solver;
  gas::GasSolver g(grid, gas::Boundaries{}, gas::GasProperties{}, settings);
  gas::GasFields& f = g.fields();
  const int slab_top = cells[2] / 2;
  for (int k = 0; k < slab_top; ++k)
    for (int j = 0; j < cells[1]; ++j)
      for (int i = 0; i < cells[0]; ++i) f.porosity(i, j, k) = f.porosity_old(i, j, k) = slab_porosity;
  for (int c = 0; c < 3; ++c) {
    const auto& n = f.face_porosity[c].points();
    for (int k = 0; k < std::min(slab_top, n[2]); ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          f.face_porosity[c](i, j, k) = slab_porosity;
          f.drag_coefficient[c](i, j, k) = slab_drag;
        }
    f.face_porosity_old[c] = f.face_porosity[c];
  }
  g.refresh_ghosts();
  const nvs::dem::Vec3 gravity{0.0, 0.0, -9.81};
  long long steps = 1;
  g.step(gas_step, gravity, gas_step);
  Timing t;
  double seconds = 0.0;
  long long newton = 0, cg = 0, timed = 0;
  do {
    ++steps;
    const gas::GasStepReport r = g.step(gas_step, gravity, static_cast<double>(steps) * gas_step);
    seconds += r.pressure_seconds;
    newton += r.newton_iterations;
    cg += r.cg_iterations;
    ++timed;
  } while (seconds < min_seconds);
  t.pressure_ms = 1e3 * seconds / static_cast<double>(timed);
  t.newton_per_step = static_cast<double>(newton) / static_cast<double>(timed);
  t.cg_per_step = static_cast<double>(cg) / static_cast<double>(timed);
  return t;
}

}  // namespace

int main() {
  const std::array<std::array<int, 3>, 8> grids{{{80, 1, 60}, {200, 1, 200}, {400, 1, 400}, {5, 5, 20},
                                                 {8, 8, 100}, {10, 10, 40}, {20, 20, 40}, {30, 30, 50}}};
  std::printf("gas pressure solve per step (ms): Cholesky factor against ICCG, closed box with a porous slab\n");
  std::printf("%-14s %12s %12s %10s %16s %12s %10s\n", "grid", "cholesky", "iccg", "iccg/chol", "newton (chol/ic)", "cg / step",
              "automatic");
  for (const auto& n : grids) {
    const Timing c = time_pressure(n, gas::LinearSolver::cholesky), i = time_pressure(n, gas::LinearSolver::iccg);
    gas::GridShape shape;
    shape.cells = n;
    char name[32];
    std::snprintf(name, sizeof name, "%dx%dx%d", n[0], n[1], n[2]);
    std::printf("%-14s %12.3f %12.3f %10.2f %8.2f/%-7.2f %12.1f %10s\n", name, c.pressure_ms, i.pressure_ms, i.pressure_ms / c.pressure_ms,
                c.newton_per_step, i.newton_per_step, i.cg_per_step,
                gas::linear_solver_name(gas::chosen_linear_solver(shape, gas::LinearSolver::automatic)));
    std::fflush(stdout);
  }
  return 0;
}
