#include "coarsen2d/volume_constraint.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>

namespace nvs::coarsen2d {

namespace {

// Newton steps are limited to this fraction of a height, so a poor first guess cannot push a heap
// under its neighbour (where it would have no cell and no derivative).
constexpr double max_relative_step = 0.5;
// Relative residuals below this are rounding in the cell integrals; Newton stops there once it no
// longer gains a factor 2 per iteration.
constexpr double rounding_floor = 1e-10;
constexpr int max_halvings = 40;
constexpr int max_lifts = 5;
constexpr double lift_fraction = 1e-9;  // of L, in height units times tan(alpha)

}  // namespace

namespace {

bool any_hidden(const std::vector<CellIntegrals>& cells) {
  return std::any_of(cells.begin(), cells.end(), [](const CellIntegrals& c) { return c.hidden; });
}

// A starting guess may put a heap under a neighbour (no cell, no derivative): lift each hidden heap
// just above the highest neighbouring surface at its apex.
void lift_hidden(std::vector<Cone>& cones, std::vector<CellIntegrals>& cells, const ConeModel& model,
                 const CellOptions& cell_options) {
  for (int attempt = 0; attempt < max_lifts && any_hidden(cells); ++attempt) {
    for (std::size_t i = 0; i < cones.size(); ++i) {
      if (!cells[i].hidden) continue;
      double top = 0.0;
      for (std::size_t j = 0; j < cones.size(); ++j) {
        if (j != i) {
          top = std::max(top, cones[j].h - model.tan_alpha * std::hypot(cones[i].x - cones[j].x, cones[i].y - cones[j].y));
        }
      }
      cones[i].h = std::max(cones[i].h, top + lift_fraction * model.tan_alpha * model.L);
    }
    cells = cone_cells(cones, model, cell_options);
  }
}

}  // namespace

HeightSolve solve_heights(std::vector<Cone>& cones, const std::vector<double>& materials, const ConeModel& model,
                          const CellOptions& cell_options, const HeightSolveOptions& options) {
  const int n = static_cast<int>(cones.size());
  HeightSolve result;
  result.cells = cone_cells(cones, model, cell_options);
  lift_hidden(cones, result.cells, model, cell_options);
  double previous_worst = INFINITY;
  for (int iteration = 0;; ++iteration) {
    double worst = 0.0;
    int worst_heap = 0;
    Eigen::VectorXd residual(n);
    for (int i = 0; i < n; ++i) {
      const CellIntegrals& c = result.cells[static_cast<std::size_t>(i)];
      if (c.hidden) {
        throw SolverError("heights: heap " + std::to_string(i) + " is hidden under a neighbour at h = " +
                          format_double(cones[static_cast<std::size_t>(i)].h) + " and cannot hold its material " +
                          format_double(materials[static_cast<std::size_t>(i)]));
      }
      residual[i] = c.material - materials[static_cast<std::size_t>(i)];
      const double relative = std::abs(residual[i]) / materials[static_cast<std::size_t>(i)];
      if (relative > worst) {
        worst = relative;
        worst_heap = i;
      }
    }
    result.iterations = iteration;
    // Converged, or at the rounding floor of the cell integrals (the residual stopped falling).
    if (worst <= options.rel_tol || (worst <= rounding_floor && (worst >= 0.5 * previous_worst || iteration >= 3))) return result;
    previous_worst = worst;
    if (iteration >= options.max_iterations) {
      throw SolverError("heights: Newton did not converge in " + std::to_string(options.max_iterations) +
                        " iterations; heap " + std::to_string(worst_heap) + " keeps a relative material residual " +
                        format_double(worst));
    }
    std::vector<Eigen::Triplet<double>> entries;
    for (int i = 0; i < n; ++i) {
      const CellIntegrals& c = result.cells[static_cast<std::size_t>(i)];
      entries.emplace_back(i, i, c.dM_dh_self);
      for (const auto& [j, value] : c.dM_dh_neighbours) entries.emplace_back(i, j, value);
    }
    Eigen::SparseMatrix<double> jacobian(n, n);
    jacobian.setFromTriplets(entries.begin(), entries.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(jacobian);
    if (lu.info() != Eigen::Success) {
      throw SolverError("heights: the Jacobian dM/dh is singular (" + lu.lastErrorMessage() + ")");
    }
    const Eigen::VectorXd step = lu.solve(residual);
    if (lu.info() != Eigen::Success) throw SolverError("heights: SparseLU solve failed");
    double scale = 1.0;
    for (int i = 0; i < n; ++i) {
      const double limit = max_relative_step * cones[static_cast<std::size_t>(i)].h;
      if (std::abs(step[i]) > limit) scale = std::min(scale, limit / std::abs(step[i]));
    }
    // Backtrack while the step would hide a heap.
    std::vector<Cone> trial = cones;
    for (int halving = 0;; ++halving) {
      for (int i = 0; i < n; ++i) trial[static_cast<std::size_t>(i)].h = cones[static_cast<std::size_t>(i)].h - scale * step[i];
      result.cells = cone_cells(trial, model, cell_options);
      if (!any_hidden(result.cells)) break;
      if (halving >= max_halvings) {
        throw SolverError("heights: every Newton step hides a heap (step halved " + std::to_string(max_halvings) + " times)");
      }
      scale *= 0.5;
    }
    cones = trial;
  }
}

}  // namespace nvs::coarsen2d
