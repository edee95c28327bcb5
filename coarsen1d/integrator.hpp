// ODE integrators for the coarsening models, all behind one interface so that the work-precision
// study compares them on equal terms: SUNDIALS CVODE (BDF with the analytic band Jacobian, or
// Adams-Moulton with functional iteration), SUNDIALS ARKODE (explicit Dormand-Prince 5(4)) and GSL
// odeiv2 (Prince-Dormand 8(9), with merge times located by Brent's method on the step size, since
// GSL has no root finding of its own), and the project's own Dormand-Prince 5(4) specialised for
// many short merge intervals (integrator_dopri5.cpp).
#pragma once

#include "coarsen1d/ode_system.hpp"

#include <memory>
#include <string>
#include <vector>

namespace nvs::coarsen1d {

enum class IntegratorKind { cvode_bdf, cvode_adams, arkode_erk, gsl_rk8pd, dopri5 };

std::string to_string(IntegratorKind kind);
IntegratorKind parse_integrator(const std::string& text, const std::string& source);
std::vector<IntegratorKind> all_integrators();

struct SolverStats {
  long steps = 0;
  long rhs_evals = 0;
  long jacobian_evals = 0;
  long newton_iterations = 0;
  long root_evals = 0;
  long segments = 0;  // solver (re)starts: one per merge interval
};

struct AdvanceOutcome {
  double t = 0.0;
  bool root = false;
  std::vector<int> roots_found;  // indices of root functions that reached zero from above
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Starts a new merge interval of `system` at (t0, y0); the system must outlive the interval.
  virtual void begin(OdeSystem& system, double t0, const std::vector<double>& y0) = 0;
  // Integrates until the first root or until t_stop (reached exactly, by interpolation where the
  // method allows), writing the state at the returned time into y. Throws SolverError on failure.
  virtual AdvanceOutcome advance(double t_stop, std::vector<double>& y) = 0;
  // Statistics accumulated over all intervals so far.
  virtual SolverStats stats() const = 0;
};

std::unique_ptr<Integrator> make_integrator(IntegratorKind kind, double rtol);

}  // namespace nvs::coarsen1d
