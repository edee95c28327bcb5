// Independent reference for the 1D coarsening model, for tests only: it integrates the PEAK form of
// the model (thesis eq. 4.1-4.3, valley formula with the sign corrected as in
// docs/design.md section 4.1) instead of the slope form eq. 4.4-4.5 that the library integrates, with
// its own GSL odeiv2 driver and its own merge-time location. It shares nothing with coarsen1d but the
// input types.
#pragma once

#include "coarsen1d/landscape.hpp"

#include <limits>
#include <string>
#include <vector>

namespace nvs::reference {

struct XzEvent {
  double time = 0.0;
  int n_before = 0;  // heaps present just before the event
  int heap = 0;      // 0-based index among those n_before heaps of the heap whose slope reached zero
  std::string side;  // "left" (l reached zero) or "right" (r reached zero)
  std::string kind;  // "merge" (the heap disappears) or "wall" (an end heap reaches its wall)
};

struct XzResult {
  std::vector<XzEvent> events;
  // At the end of the run (t_end, or the last event when the run stops before it):
  coarsen1d::Landscape final_state;      // slope lengths, wall-heap flags set
  std::vector<int> final_ids;            // index in the initial landscape of each surviving heap
  std::vector<double> final_x, final_z;  // surviving peaks (the first initial valley is at x = z = 0)
};

// Starts from slope lengths (all positive, no wall heaps yet; on the ring sum l = sum r) and runs
// until one heap is left (ring), every heap is a wall heap (walls), or t_end. `tol` is the relative
// local error tolerance of the Prince-Dormand 8(9) stepper (the absolute one is tol times the
// shortest slope). Throws std::invalid_argument on bad input, std::runtime_error if the
// integration fails.
XzResult integrate_peak_form(const coarsen1d::Landscape& initial, const coarsen1d::ModelParams& params,
                             double tol = 1e-13, double t_end = std::numeric_limits<double>::infinity());

}  // namespace nvs::reference
