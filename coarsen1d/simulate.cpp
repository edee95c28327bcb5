// Run driver for one realisation (docs/design.md section 4.4): integrate a merge interval until a
// slope reaches zero (an integrator root), apply the events found at that instant one at a time, left
// to right (state index order), each reported with the indices of the heaps present just before it,
// then apply any further slope that is not positive at the same instant, and start the next interval.
// The run ends when one heap is left on the ring, when the state is an exact fixed point (every slope
// derivative exactly zero: equal slopes, wall heaps facing each other, C = 0), or at t_end.
#include "simulate.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"
#include "model_state.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace nvs::coarsen1d {

std::string to_string(Model model) { return model == Model::slopes ? "slopes" : "area"; }

Model parse_model(const std::string& text, const std::string& source) {
  if (text == "slopes") return Model::slopes;
  if (text == "area") return Model::area;
  throw InputError(source + ": unknown model '" + text + "' (expected slopes or area)");
}

std::string to_string(Side side) { return side == Side::left ? "left" : "right"; }
std::string to_string(EventKind kind) { return kind == EventKind::merge ? "merge" : "wall"; }

namespace {

// True when nothing can change any more: every component's derivative is exactly zero.
// y and ydot are scratch storage, kept by the caller so large runs do not allocate per interval.
bool is_stationary(ModelState& state, std::vector<double>& y, std::vector<double>& ydot) {
  OdeSystem& system = state.system();
  state.state_vector(y);
  ydot.resize(system.size());
  if (system.rhs(y.data(), ydot.data()) != 0) throw SolverError("initial state of a merge interval is outside the model's domain");
  return std::all_of(ydot.begin(), ydot.end(), [](double v) { return v == 0.0; });
}

double slope_of(const Landscape& landscape, std::size_t heap, Side side) {
  return side == Side::left ? landscape.l[heap] : landscape.r[heap];
}

// Applies every active slope that is not positive, left to right, until none is left.
void apply_pending_events(ModelState& state, double t, const ModelParams& params, std::vector<MergeEvent>& events,
                          const std::vector<int>& reported_roots, const EventObserver& on_event) {
  // The roots the integrator reported come first, in state index order, tracked by heap identity
  // through the earlier merges of the same instant.
  std::vector<std::pair<int, Side>> queue;
  for (int k : reported_roots) queue.emplace_back(state.ids()[static_cast<std::size_t>(k / 2)], k % 2 == 0 ? Side::left : Side::right);
  auto apply = [&](std::size_t heap, Side side) {
    MergeEvent event;
    event.time = t;
    event.n_before = static_cast<int>(state.landscape().size());
    event.heap = static_cast<int>(heap);
    event.side = side;
    event.kind = state.apply_event(heap, side);
    events.push_back(event);
    if (on_event) on_event(event, state.landscape());
  };
  for (const auto& [id, side] : queue) {
    const auto& ids = state.ids();
    const auto it = std::find(ids.begin(), ids.end(), id);
    if (it == ids.end()) continue;
    const auto heap = static_cast<std::size_t>(it - ids.begin());
    if (!slope_is_active(state.landscape(), heap, side) || slope_of(state.landscape(), heap, side) > 0.0) continue;
    if (params.boundary == Boundary::periodic && state.landscape().size() == 1) return;
    apply(heap, side);
  }
  for (bool again = true; again;) {
    again = false;
    const Landscape& landscape = state.landscape();
    if (params.boundary == Boundary::periodic && landscape.size() == 1) return;
    for (std::size_t heap = 0; heap < landscape.size() && !again; ++heap) {
      for (Side side : {Side::left, Side::right}) {
        if (slope_is_active(landscape, heap, side) && slope_of(landscape, heap, side) <= 0.0) {
          apply(heap, side);
          again = true;
          break;
        }
      }
    }
  }
}

}  // namespace

RunResult simulate(const Landscape& initial, const ModelParams& params, const RunOptions& options,
                   const TrajectoryRequest& trajectory, const EventObserver& on_event) {
  const auto start = std::chrono::steady_clock::now();
  validate_landscape(initial, params.boundary, "initial landscape");
  // Default absolute tolerance: rtol times a thousandth of the shortest initial slope (or of the
  // mean slope if that is shorter), so that merge times of slopes far below the mean stay accurate.
  const double mean_slope = initial.total_length() / (2.0 * static_cast<double>(initial.size()));
  double shortest_slope = mean_slope;
  for (std::size_t i = 0; i < initial.size(); ++i) {
    if (initial.l[i] > 0.0) shortest_slope = std::min(shortest_slope, initial.l[i]);
    if (initial.r[i] > 0.0) shortest_slope = std::min(shortest_slope, initial.r[i]);
  }
  constexpr double default_atol_fraction = 1e-3;
  // Round-off floor: a slope's rate is a difference of fluxes of order C / mean (eq. 4.4-4.5), so
  // its round-off, eps C / mean, integrated over a step h, is an error eps mean h / tau with
  // tau = mean^2 / C. An absolute tolerance below eps mean would force steps far shorter than tau
  // wherever a slope near zero is driven by that noise (a 1e-30 slope beside 0.1 ones took 1e7
  // steps): such slopes are zero to the precision of the landscape.
  const double atol_floor = std::numeric_limits<double>::epsilon() * mean_slope;
  if (options.atol > 0.0 && options.atol < atol_floor)
    throw InputError("absolute tolerance (--atol) " + format_double(options.atol) + " is below the round-off floor " +
                     format_double(atol_floor) + " of this landscape (machine epsilon times its mean slope " +
                     format_double(mean_slope) + ")");
  const double atol = options.atol > 0.0 ? options.atol
                                         : std::max(options.rtol * default_atol_fraction * shortest_slope, atol_floor);
  std::unique_ptr<ModelState> state =
      options.model == Model::slopes ? make_slope_model_state(initial, params, atol)
                                     : make_area_model_state(initial, params, atol, options.bed_height_fraction);
  auto integrator = make_integrator(options.integrator, options.rtol);

  RunResult result;
  const bool tracing = trajectory.every > 0.0 && trajectory.observer;
  double t = 0.0;
  double next_output = 0.0;
  auto emit_until = [&](double t_limit) {
    while (tracing && next_output <= t_limit && next_output <= options.t_end) {
      trajectory.observer(state->snapshot(next_output));
      next_output += trajectory.every;
    }
  };
  std::vector<double> y, ydot;
  for (;;) {
    const bool ring_done = params.boundary == Boundary::periodic && state->landscape().size() == 1;
    if (ring_done || is_stationary(*state, y, ydot)) {
      if (std::isfinite(options.t_end)) {
        emit_until(options.t_end);
        t = std::max(t, options.t_end);
      } else {
        emit_until(t);
      }
      break;
    }
    state->state_vector(y);
    integrator->begin(state->system(), t, y);
    AdvanceOutcome outcome;
    for (;;) {
      const double t_stop = tracing ? std::min(next_output, options.t_end) : options.t_end;
      outcome = integrator->advance(t_stop, y);
      state->load(y);
      t = outcome.t;
      if (outcome.root) break;
      if (tracing && t == next_output) {
        trajectory.observer(state->snapshot(t));
        next_output += trajectory.every;
      }
      if (t >= options.t_end) break;
    }
    if (!outcome.root) break;
    apply_pending_events(*state, t, params, result.events, outcome.roots_found, on_event);
  }
  result.final_state = state->landscape();
  result.t_final = t;
  result.stats = integrator->stats();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace nvs::coarsen1d
