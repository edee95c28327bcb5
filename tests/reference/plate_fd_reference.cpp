// Static stressed plate D lap(lap(w)) - T lap(w) = p, simply supported on [0,a] x [0,b], by direct
// finite differences (reference for tests only; shares nothing with plate_mechanics/).
// Method: because w = 0 and lap(w) = 0 on the rim, v = lap(w) also vanishes there, and the
// fourth-order problem splits into two Dirichlet problems with the 5-point Laplacian L_h:
//   D > 0:  (D L_h - T I) v = p,  then  L_h w = v;      D = 0:  -T L_h w = p.
// -L_h is symmetric positive definite, so each system is solved as SPD with Eigen's SimplicialLDLT
// (both share one sparsity pattern, hence one symbolic analysis). The scheme is second order; the
// solves at spacing h and h/2 (nested nodes) are combined as (4 w_{h/2} - w_h) / 3. Values off the
// nodes come from tensor-product 4-point Lagrange interpolation including the zero rim values.
// Returns the extrapolated w, the Richardson error estimate |w_{h/2} - w_h| / 3 of the fine value,
// and the fine grid's node counts.
#include "plate_fd_reference.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace nvs::reference {
namespace {

constexpr int kMinNodes = 3;         // the 4-point interpolation stencil needs >= 5 grid points incl. rim
constexpr int kStencil = 4;          // points per direction of the Lagrange interpolation
constexpr double kNodeSnap = 1e-10;  // in units of h: a query this close to a node is that node,
                                     // so that node values are returned exactly
constexpr double kRichardsonFactor = 3.0;  // 2^2 - 1 for a second-order scheme and halved spacing

using SpMat = Eigen::SparseMatrix<double>;
using Solver = Eigen::SimplicialLDLT<SpMat>;

struct Grid {
  int nx = 0, ny = 0;  // interior nodes
  double hx = 0.0, hy = 0.0;
  int index(int i, int j) const { return (j - 1) * nx + (i - 1); }  // interior i, j are 1-based
  int size() const { return nx * ny; }
};

// shift * I - L_h (homogeneous Dirichlet rim), which is SPD for shift >= 0.
SpMat shifted_negative_laplacian(const Grid& g, double scale, double shift) {
  const double cx = scale / (g.hx * g.hx);
  const double cy = scale / (g.hy * g.hy);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(g.size()) * 5);
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const int k = g.index(i, j);
      entries.emplace_back(k, k, 2.0 * cx + 2.0 * cy + shift);
      if (i > 1) entries.emplace_back(k, g.index(i - 1, j), -cx);
      if (i < g.nx) entries.emplace_back(k, g.index(i + 1, j), -cx);
      if (j > 1) entries.emplace_back(k, g.index(i, j - 1), -cy);
      if (j < g.ny) entries.emplace_back(k, g.index(i, j + 1), -cy);
    }
  }
  SpMat m(g.size(), g.size());
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

void factorize(Solver& solver, const SpMat& m, const char* what) {
  solver.factorize(m);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error(std::string("fd_plate_deflection: SimplicialLDLT factorization of the ") + what +
                             " matrix failed");
}

Eigen::VectorXd solve(const Solver& solver, const Eigen::VectorXd& rhs, const char* what) {
  Eigen::VectorXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error(std::string("fd_plate_deflection: SimplicialLDLT solve of the ") + what +
                             " system failed");
  return x;
}

// Interior nodal deflections on grid g.
Eigen::VectorXd solve_grid(const Grid& g, double D, double T, double p) {
  const Eigen::VectorXd load = Eigen::VectorXd::Constant(g.size(), p);
  const SpMat poisson = shifted_negative_laplacian(g, 1.0, 0.0);
  Solver solver;
  solver.analyzePattern(poisson);
  if (D == 0.0) {
    // -T L_h w = p
    factorize(solver, poisson, "membrane");
    return solve(solver, load / T, "membrane");
  }
  // (D L_h - T I) v = p  <=>  (D (-L_h) + T I) v = -p
  Eigen::VectorXd v;
  if (T == 0.0) {
    factorize(solver, poisson, "Poisson");
    v = solve(solver, -load / D, "bending");
  } else {
    factorize(solver, shifted_negative_laplacian(g, D, T), "Helmholtz");
    v = solve(solver, -load, "Helmholtz");
    factorize(solver, poisson, "Poisson");
  }
  // L_h w = v  <=>  (-L_h) w = -v
  return solve(solver, -v, "Poisson");
}

// Stencil start (0-based among the nx + 2 points incl. rim) and Lagrange weights at s = x / h.
struct Weights {
  int first = 0;
  std::array<double, kStencil> w{};
};

Weights lagrange_weights(double s, int n_interior) {
  const double nearest = std::round(s);
  if (std::abs(s - nearest) < kNodeSnap) s = nearest;
  const int last_first = n_interior + 1 - (kStencil - 1);  // keeps the stencil on the grid
  Weights out;
  out.first = std::clamp(static_cast<int>(std::floor(s)) - 1, 0, last_first);
  const double t = s - out.first;  // stencil nodes at t = 0, 1, 2, 3: integer node t gives exact 1/0
  for (int k = 0; k < kStencil; ++k) {
    double wk = 1.0;
    for (int m = 0; m < kStencil; ++m)
      if (m != k) wk *= (t - m) / static_cast<double>(k - m);
    out.w[static_cast<std::size_t>(k)] = wk;
  }
  return out;
}

double interpolate(const Grid& g, const Eigen::VectorXd& w, double x, double y) {
  const Weights wx = lagrange_weights(x / g.hx, g.nx);
  const Weights wy = lagrange_weights(y / g.hy, g.ny);
  double value = 0.0;
  for (int l = 0; l < kStencil; ++l) {
    const int j = wy.first + l;
    if (j == 0 || j == g.ny + 1) continue;  // rim: w = 0
    for (int k = 0; k < kStencil; ++k) {
      const int i = wx.first + k;
      if (i == 0 || i == g.nx + 1) continue;
      value += wx.w[static_cast<std::size_t>(k)] * wy.w[static_cast<std::size_t>(l)] * w[g.index(i, j)];
    }
  }
  return value;
}

}  // namespace

FdPlateResult fd_plate_deflection(double a, double b, double D, double T, double p, double x, double y, int n) {
  for (double v : {a, b, D, T, p, x, y})
    if (!std::isfinite(v)) throw std::invalid_argument("fd_plate_deflection: non-finite argument");
  if (!(a > 0.0) || !(b > 0.0)) throw std::invalid_argument("fd_plate_deflection: a and b must be positive");
  if (n < kMinNodes) throw std::invalid_argument("fd_plate_deflection: n must be at least 3");
  if (D < 0.0 || T < 0.0 || (D == 0.0 && T == 0.0))
    throw std::invalid_argument("fd_plate_deflection: need D >= 0 and T >= 0, not both zero");
  if (x < 0.0 || x > a || y < 0.0 || y > b)
    throw std::invalid_argument("fd_plate_deflection: point outside [0,a] x [0,b]");

  // Coarse grid: n interior nodes along the shorter side, the longer side's interval count rounded
  // so that hx ~ hy (the 5-point error constants are then those of an isotropic grid).
  const double short_side = std::min(a, b);
  const double long_side = std::max(a, b);
  const int n_long = std::max(kMinNodes, static_cast<int>(std::lround(long_side / short_side * (n + 1))) - 1);
  const int cnx = a <= b ? n : n_long;
  const int cny = a <= b ? n_long : n;

  auto make_grid = [&](int nx, int ny) {
    return Grid{nx, ny, a / (nx + 1), b / (ny + 1)};
  };
  const Grid coarse = make_grid(cnx, cny);
  const Grid fine = make_grid(2 * cnx + 1, 2 * cny + 1);  // halves h, every coarse node kept

  const double w_coarse = interpolate(coarse, solve_grid(coarse, D, T, p), x, y);
  const double w_fine = interpolate(fine, solve_grid(fine, D, T, p), x, y);

  FdPlateResult r;
  r.w = w_fine + (w_fine - w_coarse) / kRichardsonFactor;
  r.error_estimate = std::abs(w_fine - w_coarse) / kRichardsonFactor;
  r.nx = fine.nx;
  r.ny = fine.ny;
  return r;
}

}  // namespace nvs::reference
