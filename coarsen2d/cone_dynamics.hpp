// One realisation of the 2D coarsening model (thesis section 4.8; docs/design.md section 5):
//   apexes move by eq. 4.8-4.9, dx_i/dt = -C Ic_i / I3_i, dy_i/dt = -C Is_i / I3_i;
//   heights follow from each heap's material, held fixed between events (volume_constraint.hpp),
//   by one of two methods (measured in docs/coarsen2d.md):
//   - index-reduced (default): the heights join the apexes in the ODE, dh/dt from the differentiated
//     constraint; each right-hand side corrects the integrated heights onto the constraint by one
//     linearised Newton step (and the velocities with them), so one cell computation and one
//     sparse factorisation suffice away from merges; after every merge the heights are solved anew;
//   - newton: the ODE holds the apexes only and every right-hand side solves the constraint by
//     Newton's method to 1e-10 (two to four cell computations);
//   integrated by SUNDIALS CVODE (Adams-Moulton, fixed-point iteration: one or two right-hand sides per
//   step; a trial point where a heap is hidden is retried with a smaller step), with its root finding
//   for events:
//   - merge: two neighbouring apexes meet. Measured (docs/coarsen2d.md): a small heap approaching a
//     larger one under a fixed material is pushed up until the two heights agree as the apexes meet,
//     at a finite closing speed; it never becomes hidden. The event is the apex distance falling to
//     merge_distance L (closer, the cell integrals lose digits to the cancellation in |d|^2 - delta^2);
//     the merge time recorded is extrapolated to the meeting at the closing speed, and the lower heap
//     joins the higher (materials summed, the higher's apex kept);
//   - squeeze: rarely, a heap squeezed by several neighbours reaches a state where no heights hold
//     every material before any apex meets (the constraint ends, docs/design.md section 5.4); it
//     then joins the neighbour it is closest to being hidden under, at the last solvable state
//     (counted apart);
//   - wall: an apex reaches a reflecting wall. A heap there is one with its mirror image, so its
//     normal velocity is zero from then on (it may slide along the wall); a heap in a corner is fixed,
//     and a run whose heaps are all in corners is static and ends.
// Between events the number of unknowns is fixed; each event starts a fresh CVODE problem.
#pragma once

#include "coarsen2d/cell_integrals.hpp"

#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace nvs::coarsen2d {

enum class HeightMethod { index_reduced, newton };

HeightMethod parse_height_method(std::string_view text, std::string_view option);
std::string to_string(HeightMethod method);

struct RunOptions {
  HeightMethod heights = HeightMethod::index_reduced;
  double height_tolerance_ratio = 1.0;  // heights' tolerance relative to rtol (index-reduced: they only predict)
  bool audit_steps = false;              // evaluate the constraint at every step (newton: always)
  bool observer_evaluates = true;        // the observer's heaps carry heights and areas on the constraint
  double rtol = 1e-8;                                    // CVODE relative tolerance (absolute: rtol 1e-3 L)
  double t_end = std::numeric_limits<double>::infinity();  // stop here if heaps remain
  double merge_distance = 1e-4;                          // apex distance of a merge, relative to L
  CellOptions cells;
};

struct MergeEvent {
  double time = 0.0;
  int n_before = 0;
  int heap = 0;  // id (row of the initial state) of the heap that disappears
  int into = 0;  // id of the heap it joins
};

struct HeapState {
  int id = 0;
  Cone cone;
  double material = 0.0;
  bool on_wall_x = false, on_wall_y = false;  // pinned to a wall in x / y
  double area = 0.0;                          // cell area at the last step
};

struct RunResult {
  std::vector<MergeEvent> events;
  std::vector<HeapState> final_heaps;  // at t_end or after the last merge
  double t_final = 0.0;
  long long steps = 0, rhs_evaluations = 0, newton_iterations = 0;
  double max_material_drift = 0.0;  // largest relative |M_i - M_i^0| seen: at every step with
                                    // newton or audit_steps, else at every merge and trajectory sample
  int squeeze_merges = 0;           // merges where the heights could no longer hold the materials
  double wall_time_s = 0.0;
};

// Called at every accepted step with the time and the current heaps (for trajectories). Unless
// RunOptions::observer_evaluates, the index-reduced heights are the integrator's (off the
// constraint by its local error) and the areas those of the last evaluation, saving two cell
// computations per step.
using StepObserver = std::function<void(double t, const std::vector<HeapState>& heaps)>;

RunResult simulate_cones(const std::vector<Cone>& initial, const ConeModel& model, const RunOptions& options,
                         const StepObserver& observer = {});

}  // namespace nvs::coarsen2d
