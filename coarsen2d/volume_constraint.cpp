#include "coarsen2d/volume_constraint.hpp"

#include "coarsen2d/klu_factorisation.hpp"
#include "common/error.hpp"
#include "common/number_format.hpp"

#include <Eigen/SparseCore>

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
// A Newton step recomputes the cells of the heaps whose height or material it moves by more than this
// relative amount, and their neighbours; the rest move to first order (updated_cells), an error of
// order 1e-12, below the rounding floor.
constexpr double local_update_change = 1e-6;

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

ConstraintLinearisation::ConstraintLinearisation(const std::vector<CellIntegrals>& cells)
    : cells_(cells) {
  const int n = static_cast<int>(cells.size());
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    const CellIntegrals& c = cells[static_cast<std::size_t>(i)];
    if (c.hidden) throw SolverError("heights: heap " + std::to_string(i) + " is hidden under a neighbour and cannot hold its material");
    entries.emplace_back(i, i, c.dM_dh_self);
    for (const auto& [j, value] : c.dM_dh_neighbours) entries.emplace_back(i, j, value);
  }
  Eigen::SparseMatrix<double> jacobian(n, n);
  jacobian.setFromTriplets(entries.begin(), entries.end());
  lu_ = std::make_unique<KluFactorisation>(jacobian);
}

ConstraintLinearisation::~ConstraintLinearisation() = default;

std::vector<double> ConstraintLinearisation::height_correction(const std::vector<double>& materials) const {
  Eigen::VectorXd residual(static_cast<Eigen::Index>(cells_.size()));
  for (std::size_t i = 0; i < cells_.size(); ++i) residual[static_cast<Eigen::Index>(i)] = materials[i] - cells_[i].material;
  const Eigen::VectorXd step = lu_->solve(residual);
  return {step.data(), step.data() + step.size()};
}

std::vector<double> ConstraintLinearisation::height_rates(const std::vector<double>& apex_velocities) const {
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(cells_.size()));
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const CellIntegrals& c = cells_[i];
    double rate = c.dM_dc_self[0] * apex_velocities[2 * i] + c.dM_dc_self[1] * apex_velocities[2 * i + 1];
    for (const auto& [k, d] : c.dM_dc_neighbours) {
      rate += d[0] * apex_velocities[2 * static_cast<std::size_t>(k)] + d[1] * apex_velocities[2 * static_cast<std::size_t>(k) + 1];
    }
    rhs[static_cast<Eigen::Index>(i)] = -rate;
  }
  const Eigen::VectorXd rates = lu_->solve(rhs);
  return {rates.data(), rates.data() + rates.size()};
}

HeightSolve solve_heights(std::vector<Cone>& cones, const std::vector<double>& materials, const ConeModel& model,
                          const CellOptions& cell_options, const HeightSolveOptions& options,
                          const std::vector<std::vector<int>>& neighbours) {
  const int n = static_cast<int>(cones.size());
  HeightSolve result;
  result.cells = neighbours.empty() ? cone_cells(cones, model, cell_options) : cone_cells_near(cones, neighbours, model, cell_options);
  lift_hidden(cones, result.cells, model, cell_options);
  double previous_worst = INFINITY;
  for (int iteration = 0;; ++iteration) {
    double worst = 0.0;
    int worst_heap = 0;
    for (int i = 0; i < n; ++i) {
      const CellIntegrals& c = result.cells[static_cast<std::size_t>(i)];
      if (c.hidden) {
        throw SolverError("heights: heap " + std::to_string(i) + " is hidden under a neighbour at h = " +
                          format_double(cones[static_cast<std::size_t>(i)].h) + " and cannot hold its material " +
                          format_double(materials[static_cast<std::size_t>(i)]));
      }
      const double relative = std::abs(c.material - materials[static_cast<std::size_t>(i)]) / materials[static_cast<std::size_t>(i)];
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
    const std::vector<double> correction = ConstraintLinearisation(result.cells).height_correction(materials);
    double scale = 1.0;
    for (int i = 0; i < n; ++i) {
      const double limit = max_relative_step * cones[static_cast<std::size_t>(i)].h;
      if (std::abs(correction[static_cast<std::size_t>(i)]) > limit) scale = std::min(scale, limit / std::abs(correction[static_cast<std::size_t>(i)]));
    }
    // Backtrack while the step would hide a heap.
    std::vector<Cone> trial = cones;
    const std::vector<CellIntegrals> at_cones = std::move(result.cells);
    for (int halving = 0;; ++halving) {
      for (int i = 0; i < n; ++i) trial[static_cast<std::size_t>(i)].h = cones[static_cast<std::size_t>(i)].h + scale * correction[static_cast<std::size_t>(i)];
      result.cells = updated_cells(at_cones, cones, trial, model, local_update_change, cell_options);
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
