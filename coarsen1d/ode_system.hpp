// The narrow interface between a coarsening model and the ODE integrators: a right-hand side, one
// root function per slope (root 2i is l_i, root 2i+1 is r_i; a slope reaching zero from above is
// a merge or wall event) and, optionally, the entries of a band Jacobian.
#pragma once

#include <cstddef>
#include <vector>

namespace nvs::coarsen1d {

struct JacobianEntry {
  int row;
  int col;
  double value;
};

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual std::size_t size() const = 0;
  // Returns 0 on success, 1 when y is outside the model's domain (a slope sum not positive), which
  // the integrators treat as a recoverable failure and retry with a smaller step.
  virtual int rhs(const double* y, double* ydot) = 0;
  virtual std::size_t root_count() const = 0;
  // Inactive roots (a wall heap's fixed outer slope) are reported as +1.
  virtual void roots(const double* y, double* g) = 0;
  // Jacobian entries d ydot_row / d y_col; false if the model has no analytic Jacobian (the
  // integrator then uses difference quotients). Most entries lie within the stated bandwidths;
  // those that do not (the ring's wrap-around) make the band an approximation.
  virtual bool jacobian(const double* y, std::vector<JacobianEntry>& entries) = 0;
  virtual int upper_bandwidth() const = 0;
  virtual int lower_bandwidth() const = 0;
  virtual bool band_is_exact() const = 0;
  // Absolute tolerance for component i.
  virtual double absolute_tolerance(std::size_t i) const = 0;

  // Time for the first slope to reach zero at its present rate (or, if none is shrinking, for the
  // fastest component to change by its own size): the scale of the interval's first step.
  virtual double time_scale(const double* y) = 0;

  // s^2/C with s the mean slope length: the time in which slopes change by their own size, and
  // the growth time of the unstable modes of symmetric states (section 4.6). Implicit methods must
  // not step far beyond it, or they damp those instabilities away.
  virtual double characteristic_time() const = 0;

  // Linear invariants of the model (sum l and sum r on the ring, their total with walls): writes
  // into `correction` the change of y that restores them to their values at the start of the
  // interval, shared among the slopes in proportion to their squares (the smallest change in a
  // relative norm, which leaves nearly vanished slopes alone). Returns false if the model has no
  // such invariants.
  virtual bool invariant_correction(const double* y, double* correction) const = 0;

  // The state component that root k is equal to, or -1 if root k is a function of the whole state.
  virtual int root_component(std::size_t k) const = 0;
};

}  // namespace nvs::coarsen1d
