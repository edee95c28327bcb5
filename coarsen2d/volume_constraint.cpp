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
constexpr double rounding_floor = 1e-11;

}  // namespace

HeightSolve solve_heights(std::vector<Cone>& cones, const std::vector<double>& materials, const ConeModel& model,
                          const CellOptions& cell_options, const HeightSolveOptions& options) {
  const int n = static_cast<int>(cones.size());
  HeightSolve result;
  double previous_worst = INFINITY;
  for (int iteration = 0;; ++iteration) {
    result.cells = cone_cells(cones, model, cell_options);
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
    if (worst <= options.rel_tol || (worst <= rounding_floor && worst >= 0.5 * previous_worst)) return result;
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
    for (int i = 0; i < n; ++i) cones[static_cast<std::size_t>(i)].h -= scale * step[i];
  }
}

}  // namespace nvs::coarsen2d
