#include "stepping_integrator.hpp"


namespace nvs::coarsen1d {

void SteppingIntegrator::restart(double t0, double horizon, const std::vector<double>& y0) {
  t_internal_ = t0;
  horizon_ = horizon;
  stepped_ = false;
  y_start_ = y0;
  pending_root_ = false;
}

AdvanceOutcome SteppingIntegrator::advance(double t_stop, std::vector<double>& y) {
  for (;;) {
    if (pending_root_) {
      if (pending_.t <= t_stop) {
        pending_root_ = false;
        y = pending_y_;
        return pending_;
      }
      interpolate(t_stop, y);
      return AdvanceOutcome{t_stop, false, {}};
    }
    if (t_internal_ >= t_stop) {
      if (stepped_) {
        interpolate(t_stop, y);
      } else {
        y = y_start_;
      }
      return AdvanceOutcome{t_stop, false, {}};
    }
    // In one-step mode the target only sets the scale of the first step, never where steps end.
    StepResult step = take_step(t_internal_ + horizon_);
    stepped_ = true;
    t_internal_ = step.t_internal;
    if (step.root) {
      pending_ = AdvanceOutcome{step.t, true, std::move(step.roots_found)};
      pending_y_.assign(step_state(), step_state() + state_size());
      pending_root_ = true;
    }
  }
}

}  // namespace nvs::coarsen1d
