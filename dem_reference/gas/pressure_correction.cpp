// Newton iterations on the gas pressure, each correction through a sparse Cholesky factor or ICCG
// (pressure_correction.hpp; thesis eq. 2.18-2.21). Cells are numbered i + nx (j + ny k) in the
// linear system.
#include "dem_reference/gas/pressure_correction.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace nvs::dem::gas {

namespace {
// The largest cross-section (product of the two smaller cell counts) a 3D grid's Cholesky factor
// still beats ICCG on: 8 x 8 x 100 cells 1.15 times faster, 10 x 10 x 40 3.1 times slower
// (bench/gas_linear_solvers.cpp).
constexpr long long largest_factored_cross_section = 64;
}  // namespace

LinearSolver chosen_linear_solver(const GridShape& grid, LinearSolver asked) {
  if (asked != LinearSolver::automatic) return asked;
  std::array<long long, 3> n{grid.cells[0], grid.cells[1], grid.cells[2]};
  std::sort(n.begin(), n.end());
  return n[0] == 1 || n[0] * n[1] <= largest_factored_cross_section ? LinearSolver::cholesky : LinearSolver::iccg;
}

const char* linear_solver_name(LinearSolver solver) {
  switch (solver) {
    case LinearSolver::automatic: return "automatic";
    case LinearSolver::cholesky: return "cholesky";
    case LinearSolver::iccg: return "iccg";
  }
  return "?";
}

PressureCorrection::PressureCorrection(const GridShape& grid, const Boundaries& boundaries, const GasProperties& gas,
                                       const PressureSolveSettings& settings)
    : grid_(grid), boundaries_(boundaries), gas_(gas), settings_(settings),
      solver_(chosen_linear_solver(grid, settings.linear_solver)) {
  for (int c = 0; c < 3; ++c) {
    const int cells = grid.cells[c];
    const bool periodic = side(boundaries, c, 0).kind == SideKind::periodic;
    first_face_[c] = periodic || side(boundaries, c, 0).kind == SideKind::pressure ? 0 : 1;
    end_face_[c] = periodic ? cells : side(boundaries, c, 1).kind == SideKind::pressure ? cells + 1 : cells;
    flux_[c] = Field(face_points(grid, c), 0.0);
  }
  const auto n = static_cast<Eigen::Index>(grid.cell_count());
  deficit_.resize(n);
  correction_.resize(n);
  jacobian_.resize(n, n);
  cg_.setMaxIterations(settings.max_cg_iterations);
}

void PressureCorrection::update_velocities(GasFields& f, const std::array<Field, 3>& momentum, double dt) {
  for (int c = 0; c < 3; ++c) {
    Field& u = f.velocity[c];
    const Field& eps = f.face_porosity[c];
    const Field& beta = f.drag_coefficient[c];
    const Field& p = f.pressure;
    const Field& rho = f.density;
    const Offset e = unit(c);
    const double dt_over_h = dt / grid_.spacing_along(c);
    for_each_unknown_face(c, [&](int i, int j, int k) {
      const double gradient_term = dt_over_h * eps(i, j, k) * (p(i, j, k) - p(i - e.i, j - e.j, k - e.k));
      u(i, j, k) = (momentum[c](i, j, k) - gradient_term) / (eps(i, j, k) * on_face(rho, e, i, j, k) + dt * beta(i, j, k));  // eq. 2.18
    });
    fill_velocity_ghosts(u, c, boundaries_);
  }
}

double PressureCorrection::deficit(const GasFields& f, const Field& old_mass, double dt) {
  for (int c = 0; c < 3; ++c) {
    const Field& u = f.velocity[c];
    const Field& eps = f.face_porosity[c];
    const Offset e = unit(c);
    const auto& n = u.points();
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const double rho_f = on_face(f.density, e, i, j, k);
          flux_[c](i, j, k) = eps(i, j, k) * rho_f * u(i, j, k);
        }
  }
  const auto& cells = grid_.cells;
  double largest = 0.0;
  Eigen::Index q = 0;
  for (int k = 0; k < cells[2]; ++k)
    for (int j = 0; j < cells[1]; ++j)
      for (int i = 0; i < cells[0]; ++i, ++q) {
        const double mass = f.porosity(i, j, k) * f.density(i, j, k);
        double d = (mass - old_mass(i, j, k)) / dt;  // eq. 2.19
        for (int c = 0; c < 3; ++c) {
          const Offset e = unit(c);
          d += (flux_[c](i + e.i, j + e.j, k + e.k) - flux_[c](i, j, k)) / grid_.spacing_along(c);
        }
        deficit_[q] = d;
        const double relative = std::abs(d) * dt / mass;
        largest = std::isfinite(relative) ? std::max(largest, relative) : relative;
        if (!std::isfinite(largest)) return largest;
      }
  return largest;
}

void PressureCorrection::build_jacobian(const GasFields& f, double dt) {
  const auto& cells = grid_.cells;
  auto number = [&](int i, int j, int k) {
    return static_cast<Eigen::Index>(i + cells[0] * (j + static_cast<Eigen::Index>(cells[1]) * k));
  };
  triplets_.clear();
  const double compressibility = gas_.compressibility();
  for (int k = 0; k < cells[2]; ++k)
    for (int j = 0; j < cells[1]; ++j)
      for (int i = 0; i < cells[0]; ++i) triplets_.emplace_back(number(i, j, k), number(i, j, k), f.porosity(i, j, k) * compressibility / dt);
  for (int c = 0; c < 3; ++c) {
    const Field& eps = f.face_porosity[c];
    const Field& beta = f.drag_coefficient[c];
    const Offset e = unit(c);
    const double h = grid_.spacing_along(c);
    for_each_unknown_face(c, [&](int i, int j, int k) {
      const double rho_f = on_face(f.density, e, i, j, k);
      const double a = dt * eps(i, j, k) * eps(i, j, k) * rho_f / ((eps(i, j, k) * rho_f + dt * beta(i, j, k)) * h * h);
      // The face's two cells; one beyond a pressure side is held (no unknown), one across a
      // periodic side wraps round.
      int below[3] = {i - e.i, j - e.j, k - e.k}, above[3] = {i, j, k};
      const bool below_inside = below[c] >= 0 || side(boundaries_, c, 0).kind == SideKind::periodic;
      const bool above_inside = above[c] < cells[c];
      if (below[c] < 0) below[c] += cells[c];
      if (below_inside && above_inside && below[c] == above[c]) return;  // one periodic cell: no gradient
      const Eigen::Index b = number(below[0], below[1], below[2]), t = number(above[0], above[1], above[2]);
      if (below_inside) triplets_.emplace_back(b, b, a);
      if (above_inside) triplets_.emplace_back(t, t, a);
      if (below_inside && above_inside) {
        triplets_.emplace_back(b, t, -a);
        triplets_.emplace_back(t, b, -a);
      }
    });
  }
  // Through an inflow side the flux eps rho U changes with the density of the cell inside (its
  // ghost mirrors it): small against the diagonal, but the smooth modes of the pressure are held
  // only by the compressibility, and without it Newton gained but 1e-3 an iteration there.
  for (int c = 0; c < 3; ++c) {
    const Offset e = unit(c);
    for (int high = 0; high < 2; ++high) {
      const Side& s = side(boundaries_, c, high);
      if (s.kind != SideKind::inflow) continue;
      const double u = c == 0 ? s.velocity.x : c == 1 ? s.velocity.y : s.velocity.z;
      const double sign = high ? 1.0 : -1.0;  // an outward flux adds to the cell's deficit
      int lo[3] = {0, 0, 0}, hi[3] = {cells[0], cells[1], cells[2]};
      lo[c] = high ? cells[c] - 1 : 0;
      hi[c] = lo[c] + 1;
      for (int k = lo[2]; k < hi[2]; ++k)
        for (int j = lo[1]; j < hi[1]; ++j)
          for (int i = lo[0]; i < hi[0]; ++i) {
            const double eps_face = f.face_porosity[c](i + high * e.i, j + high * e.j, k + high * e.k);
            triplets_.emplace_back(number(i, j, k), number(i, j, k), sign * eps_face * compressibility * u / grid_.spacing_along(c));
          }
    }
  }
  // The pattern is the same every step: after the first, each entry is added straight into its
  // place in the compressed matrix.
  if (!pattern_analysed_ || entry_slot_.size() != triplets_.size()) {
    jacobian_.setFromTriplets(triplets_.begin(), triplets_.end());
    jacobian_.makeCompressed();
    entry_slot_.clear();
    for (const auto& t : triplets_) entry_slot_.push_back(&jacobian_.coeffRef(t.row(), t.col()) - jacobian_.valuePtr());
    if (solver_ == LinearSolver::cholesky) factor_.analyzePattern(jacobian_);
    pattern_analysed_ = true;
  } else {
    double* values = jacobian_.valuePtr();
    std::fill(values, values + jacobian_.nonZeros(), 0.0);
    for (std::size_t t = 0; t < triplets_.size(); ++t) values[entry_slot_[t]] += triplets_[t].value();
  }
  if (solver_ == LinearSolver::cholesky) {
    factor_.factorize(jacobian_);
    if (factor_.info() != Eigen::Success) {
      throw SolverError("gas pressure solve: the Cholesky factorisation of the Jacobian failed (not positive definite)");
    }
    return;
  }
  cg_.compute(jacobian_);
  if (cg_.info() != Eigen::Success) {
    throw SolverError("gas pressure solve: the incomplete-Cholesky factorisation of the Jacobian failed");
  }
}

void PressureCorrection::solve_correction(double tolerance, double time, GasStepReport& report) {
  if (solver_ == LinearSolver::cholesky) {
    correction_ = factor_.solve(-deficit_);
    if (factor_.info() != Eigen::Success) {
      throw SolverError("gas pressure solve at t = " + format_double(time) + " s: the back-substitution through the Cholesky factor failed");
    }
    return;
  }
  cg_.setTolerance(tolerance);
  correction_ = cg_.solve(-deficit_);
  report.cg_iterations += cg_.iterations();
  if (cg_.info() != Eigen::Success && cg_.error() > 1e3 * tolerance) {
    throw SolverError("gas pressure solve at t = " + format_double(time) + " s: conjugate gradients stopped at relative residual " +
                      format_double(cg_.error()) + " after " + std::to_string(cg_.iterations()) + " iterations");
  }
}

void PressureCorrection::solve(GasFields& f, const std::array<Field, 3>& momentum, const Field& old_mass, double dt,
                               double time, GasStepReport& report) {
  const auto& cells = grid_.cells;
  for (int iteration = 0;; ++iteration) {
    update_velocities(f, momentum, dt);
    const double largest = deficit(f, old_mass, dt);
    report.relative_deficit = largest;
    report.newton_iterations = iteration;
    if (!std::isfinite(largest)) {
      throw SolverError("gas pressure solve at t = " + format_double(time) + " s: the mass deficit is not finite");
    }
    if (largest <= settings_.newton_tolerance) return;
    if (iteration == settings_.max_newton_iterations) {
      throw SolverError("gas pressure solve at t = " + format_double(time) + " s did not converge: relative mass deficit " +
                        format_double(largest) + " after " + std::to_string(iteration) + " Newton iterations (tolerance " +
                        format_double(settings_.newton_tolerance) + ")");
    }
    // An iterative correction is solved only as far as this iteration needs: to bring the largest deficit
    // from `largest` under the tolerance, the residual's 2-norm must fall by newton_tolerance /
    // largest, and by 1/sqrt(cells) more, as the largest entry can be that far above the 2-norm's
    // share. Never tighter than cg_tolerance.
    const double wanted = settings_.newton_tolerance / (largest * std::sqrt(static_cast<double>(deficit_.size())));
    const double tolerance = std::clamp(wanted, settings_.cg_tolerance, loosest_cg_tolerance);
    solve_correction(tolerance, time, report);
    Eigen::Index q = 0;
    for (int k = 0; k < cells[2]; ++k)
      for (int j = 0; j < cells[1]; ++j)
        for (int i = 0; i < cells[0]; ++i, ++q) f.pressure(i, j, k) += correction_[q];
    fill_pressure_ghosts(f.pressure, boundaries_, gas_.pressure);
    for (std::size_t v = 0; v < f.density.values().size(); ++v) f.density.values()[v] = gas_.density(gas_.pressure + f.pressure.values()[v]);
  }
}

}  // namespace nvs::dem::gas
