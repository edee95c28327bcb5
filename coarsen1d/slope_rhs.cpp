#include "slope_rhs.hpp"

#include <algorithm>
#include <cmath>

namespace nvs::coarsen1d {

double slope_flux(double u, double v, double C) {
  return C * u * (u - v) / ((u * u + v * v) * (u + v));
}

void slope_flux_derivatives(double u, double v, double C, double& df_du, double& df_dv) {
  const double numerator = u * (u - v);
  const double s = u * u + v * v;
  const double denominator = s * (u + v);
  const double dden_du = 2.0 * u * (u + v) + s;
  const double dden_dv = 2.0 * v * (u + v) + s;
  const double inv2 = 1.0 / (denominator * denominator);
  df_du = C * ((2.0 * u - v) * denominator - numerator * dden_du) * inv2;
  df_dv = C * (-u * denominator - numerator * dden_dv) * inv2;
}

SlopeSystem::SlopeSystem(const Landscape& landscape, const ModelParams& params, double atol)
    : heaps_(landscape.size()), params_(params), left_wall_heap_(landscape.left_wall_heap),
      right_wall_heap_(landscape.right_wall_heap), atol_(atol),
      characteristic_time_(std::pow(landscape.total_length() / (2.0 * static_cast<double>(landscape.size())), 2) / params.C),
      a_(heaps_), b_(heaps_) {
  for (std::size_t i = 0; i < heaps_; ++i) {
    sum_l_ += landscape.l[i];
    sum_r_ += landscape.r[i];
  }
}

int SlopeSystem::rhs(const double* y, double* ydot) {
  const std::size_t n = heaps_;
  const double C = params_.C;
  for (std::size_t i = 0; i < n; ++i) {
    const double l = y[2 * i];
    const double r = y[2 * i + 1];
    // a_i = f(l, r) and b_i = f(r, l) share the denominator of eq. 4.5. A trial step far past a
    // merge can leave a heap with no positive extent; such a heap has gone and exerts nothing.
    // Slightly negative single slopes keep the smooth formula.
    const double scale = l + r > 0.0 ? C / ((l * l + r * r) * (l + r)) : 0.0;
    a_[i] = l * (l - r) * scale;
    b_[i] = r * (r - l) * scale;
  }
  if (left_wall_heap_) a_[0] = b_[0] = 0.0;
  if (right_wall_heap_) a_[n - 1] = b_[n - 1] = 0.0;
  const bool periodic = params_.boundary == Boundary::periodic;
  for (std::size_t i = 0; i < n; ++i) {
    const double a_left = i > 0 ? a_[i - 1] : (periodic ? a_[n - 1] : b_[0]);
    const double b_right = i + 1 < n ? b_[i + 1] : (periodic ? b_[0] : a_[n - 1]);
    ydot[2 * i] = a_[i] - a_left;
    ydot[2 * i + 1] = b_[i] - b_right;
  }
  if (left_wall_heap_) ydot[0] = 0.0;
  if (right_wall_heap_) ydot[2 * n - 1] = 0.0;
  const double a_before_first = periodic ? a_[n - 1] : b_[0];
  ydot[2 * n] = periodic ? a_before_first - b_[0] : 0.0;
  ydot[2 * n + 1] = params_.tan_alpha * (a_before_first + b_[0]);
  return 0;
}

void SlopeSystem::roots(const double* y, double* g) {
  for (std::size_t k = 0; k < 2 * heaps_; ++k) g[k] = y[k];
  if (left_wall_heap_) g[0] = 1.0;
  if (right_wall_heap_) g[2 * heaps_ - 1] = 1.0;
}

bool SlopeSystem::jacobian(const double* y, std::vector<JacobianEntry>& entries) {
  entries.clear();
  const std::size_t n = heaps_;
  const bool periodic = params_.boundary == Boundary::periodic;
  // Derivatives of a_i = f(l_i, r_i) and b_i = f(r_i, l_i) with respect to (l_i, r_i).
  std::vector<double> da_dl(n, 0.0), da_dr(n, 0.0), db_dl(n, 0.0), db_dr(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const bool wall_heap = (i == 0 && left_wall_heap_) || (i == n - 1 && right_wall_heap_);
    if (wall_heap || !(y[2 * i] + y[2 * i + 1] > 0.0)) continue;
    slope_flux_derivatives(y[2 * i], y[2 * i + 1], params_.C, da_dl[i], da_dr[i]);
    slope_flux_derivatives(y[2 * i + 1], y[2 * i], params_.C, db_dr[i], db_dl[i]);
  }
  auto add = [&](std::size_t row, std::size_t col, double value) {
    entries.push_back({static_cast<int>(row), static_cast<int>(col), value});
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!(i == 0 && left_wall_heap_)) {
      const std::size_t row = 2 * i;
      add(row, 2 * i, da_dl[i]);
      add(row, 2 * i + 1, da_dr[i]);
      if (i > 0) {
        add(row, 2 * i - 2, -da_dl[i - 1]);
        add(row, 2 * i - 1, -da_dr[i - 1]);
      } else if (periodic) {
        add(row, 2 * n - 2, -da_dl[n - 1]);
        add(row, 2 * n - 1, -da_dr[n - 1]);
      } else {
        add(row, 0, -db_dl[0]);
        add(row, 1, -db_dr[0]);
      }
    }
    if (!(i == n - 1 && right_wall_heap_)) {
      const std::size_t row = 2 * i + 1;
      add(row, 2 * i, db_dl[i]);
      add(row, 2 * i + 1, db_dr[i]);
      if (i + 1 < n) {
        add(row, 2 * i + 2, -db_dl[i + 1]);
        add(row, 2 * i + 3, -db_dr[i + 1]);
      } else if (periodic) {
        add(row, 0, -db_dl[0]);
        add(row, 1, -db_dr[0]);
      } else {
        add(row, 2 * n - 2, -da_dl[n - 1]);
        add(row, 2 * n - 1, -da_dr[n - 1]);
      }
    }
  }
  return true;
}

double SlopeSystem::absolute_tolerance(std::size_t) const { return atol_; }

}  // namespace nvs::coarsen1d

namespace nvs::coarsen1d {

double SlopeSystem::time_scale(const double* y) {
  std::vector<double> ydot(size());
  rhs(y, ydot.data());
  double to_first_zero = INFINITY;
  double longest = 0.0, fastest = 0.0;
  for (std::size_t k = 0; k < 2 * heaps_; ++k) {
    longest = std::max(longest, std::abs(y[k]));
    fastest = std::max(fastest, std::abs(ydot[k]));
    if (y[k] > 0.0 && ydot[k] < 0.0) to_first_zero = std::min(to_first_zero, y[k] / -ydot[k]);
  }
  if (std::isfinite(to_first_zero)) return to_first_zero;
  return fastest > 0.0 ? longest / fastest : 1.0;
}

}  // namespace nvs::coarsen1d

namespace nvs::coarsen1d {

bool SlopeSystem::invariant_correction(const double* y, double* correction) const {
  const std::size_t n = heaps_;
  std::fill(correction, correction + size(), 0.0);
  double sum_l = 0.0, sum_r = 0.0, weight_l = 0.0, weight_r = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(i == 0 && left_wall_heap_)) {
      sum_l += y[2 * i];
      weight_l += y[2 * i] * y[2 * i];
    }
    if (!(i == n - 1 && right_wall_heap_)) {
      sum_r += y[2 * i + 1];
      weight_r += y[2 * i + 1] * y[2 * i + 1];
    }
  }
  double share_l = 0.0, share_r = 0.0;  // correction per unit squared slope
  if (params_.boundary == Boundary::periodic) {
    // sum l and sum r are conserved separately (the landscape closes)
    share_l = weight_l > 0.0 ? (sum_l_ - sum_l) / weight_l : 0.0;
    share_r = weight_r > 0.0 ? (sum_r_ - sum_r) / weight_r : 0.0;
  } else {
    // only the total length between the walls is conserved
    const double weight = weight_l + weight_r;
    share_l = share_r = weight > 0.0 ? (sum_l_ + sum_r_ - sum_l - sum_r) / weight : 0.0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(i == 0 && left_wall_heap_)) correction[2 * i] = share_l * y[2 * i] * y[2 * i];
    if (!(i == n - 1 && right_wall_heap_)) correction[2 * i + 1] = share_r * y[2 * i + 1] * y[2 * i + 1];
  }
  return true;
}

}  // namespace nvs::coarsen1d
