// What the run driver (simulate.cpp) needs from a coarsening model: its ODE system for the current
// merge interval, conversion between the integrator's state vector and the landscape, the merge
// rule, and absolute peak positions for trajectories. Two models implement it: the slope form
// (eq. 4.4-4.5, slope_rhs.hpp) and the area-conserving form of section 4.7 (area_model.hpp).
#pragma once

#include "coarsen1d/landscape.hpp"
#include "coarsen1d/merge_events.hpp"
#include "coarsen1d/ode_system.hpp"
#include "coarsen1d/simulate.hpp"

#include <memory>
#include <vector>

namespace nvs::coarsen1d {

class ModelState {
 public:
  virtual ~ModelState() = default;
  virtual OdeSystem& system() = 0;
  // Writes the integrator's state vector into y (reusing its storage).
  virtual void state_vector(std::vector<double>& y) const = 0;
  // Takes the integrator's state at the current time; landscape() then reflects it.
  virtual void load(const std::vector<double>& y) = 0;
  virtual const Landscape& landscape() const = 0;
  // Applies the merge rule to slope `side` of heap `heap` and prepares the next interval's system.
  virtual EventKind apply_event(std::size_t heap, Side side) = 0;
  virtual Snapshot snapshot(double t) const = 0;
  // Stable ids of the heaps present, left to right.
  virtual const std::vector<int>& ids() const = 0;
};

std::unique_ptr<ModelState> make_slope_model_state(const Landscape& initial, const ModelParams& params, double atol);
std::unique_ptr<ModelState> make_area_model_state(const Landscape& initial, const ModelParams& params, double atol,
                                                  double bed_height_fraction);

}  // namespace nvs::coarsen1d
