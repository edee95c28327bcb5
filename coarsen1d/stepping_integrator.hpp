// Shared driver logic for the SUNDIALS integrators: step one step at a time, report roots, and
// produce output at requested times by dense-output interpolation, so that the step sequence (and
// hence every merge time) does not depend on which output times were asked for.
#pragma once

#include "coarsen1d/integrator.hpp"

#include <vector>

namespace nvs::coarsen1d {

class SteppingIntegrator : public Integrator {
 public:
  AdvanceOutcome advance(double t_stop, std::vector<double>& y) final;

 protected:
  struct StepResult {
    double t = 0.0;        // time reached (the root's time when root is set)
    double t_internal = 0.0;  // where the integrator's own state now is
    bool root = false;
    std::vector<int> roots_found;
  };
  // Takes one internal step towards tout (which only sets the scale of the first step), writing
  // the state at StepResult::t where step_state() points.
  virtual StepResult take_step(double tout) = 0;
  // State at t, which lies inside the last internal step.
  virtual void interpolate(double t, std::vector<double>& y) = 0;
  virtual const double* step_state() const = 0;
  virtual std::size_t state_size() const = 0;
  // Starts an interval at t0; `horizon` (the system's time scale) bounds the integrator's
  // first-step estimate when the output time is unbounded.
  void restart(double t0, double horizon, const std::vector<double>& y0);

 private:
  double t_internal_ = 0.0;
  double horizon_ = 1.0;
  bool stepped_ = false;            // no dense output exists before the first step
  std::vector<double> y_start_;
  bool pending_root_ = false;
  AdvanceOutcome pending_;
  std::vector<double> pending_y_;
};

}  // namespace nvs::coarsen1d
