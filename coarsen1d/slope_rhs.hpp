// Slope form of the 1D coarsening model, eq. 4.4-4.5 with the misprint r_{-1} -> r_{i-1} corrected:
//   dl_i/dt = f(l_i, r_i) - f(l_{i-1}, r_{i-1}),   dr_i/dt = f(r_i, l_i) - f(r_{i+1}, l_{i+1}),
//   f(u, v) = C u (u - v) / ((u^2 + v^2)(u + v)).
// Writing a_i = f(l_i, r_i) and b_i = f(r_i, l_i): a_i - b_i = dx_i/dt (eq. 4.1), and the valley
// between heaps i-1 and i moves at a_{i-1} - b_i, its height at tan(alpha) (a_{i-1} + b_i).
// Periodic ring: indices wrap. Walls: a mirror heap beyond each wall, a_{-1} := b_0 and
// b_N := a_{N-1}, so the wall valleys stay put. A wall heap is its own mirror: a = b = 0.
// State layout y = (l_0, r_0, l_1, r_1, ..., X0, Z0), interleaved so the Jacobian is banded
// (two bands either side); X0, Z0 are the position and height of the valley left of heap 0, which
// feed nothing back and give the peaks' absolute positions and heights for trajectories.
#pragma once

#include "coarsen1d/landscape.hpp"
#include "coarsen1d/ode_system.hpp"

namespace nvs::coarsen1d {

// eq. 4.5; exactly 0 for u == v.
double slope_flux(double u, double v, double C);

// Partial derivatives of slope_flux with respect to u and v.
void slope_flux_derivatives(double u, double v, double C, double& df_du, double& df_dv);

class SlopeSystem final : public OdeSystem {
 public:
  SlopeSystem(const Landscape& landscape, const ModelParams& params, double atol);

  std::size_t heaps() const { return heaps_; }
  std::size_t size() const override { return 2 * heaps_ + 2; }
  int rhs(const double* y, double* ydot) override;
  std::size_t root_count() const override { return 2 * heaps_; }
  void roots(const double* y, double* g) override;
  bool jacobian(const double* y, std::vector<JacobianEntry>& entries) override;
  int upper_bandwidth() const override { return 2; }
  int lower_bandwidth() const override { return 2; }
  bool band_is_exact() const override { return params_.boundary == Boundary::walls; }
  double absolute_tolerance(std::size_t i) const override;
  double time_scale(const double* y) override;
  int root_component(std::size_t k) const override { return static_cast<int>(k); }
  double characteristic_time() const override { return characteristic_time_; }
  bool invariant_correction(const double* y, double* correction) const override;

 private:
  std::size_t heaps_;
  ModelParams params_;
  bool left_wall_heap_;
  bool right_wall_heap_;
  double atol_;
  double characteristic_time_;
  double sum_l_ = 0.0, sum_r_ = 0.0;  // invariants at the start of the interval
  std::vector<double> a_, b_;
};

}  // namespace nvs::coarsen1d
