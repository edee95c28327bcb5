// One realisation of the 1D coarsening model: integrate between merges, detect each merge as a root
// of the slope lengths, apply the merge rule of docs/design.md section 4.4, and continue until one
// heap is left (ring), nothing can move any more (walls, or an exactly stationary state) or t_end.
#pragma once

#include "coarsen1d/integrator.hpp"
#include "coarsen1d/landscape.hpp"

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace nvs::coarsen1d {

enum class Model { slopes, area };
std::string to_string(Model model);
Model parse_model(const std::string& text, const std::string& source);

enum class Side { left, right };
enum class EventKind { merge, wall };

struct MergeEvent {
  double time = 0.0;
  int n_before = 0;  // heaps present just before the event
  int heap = 0;      // 0-based index among those n_before heaps of the heap whose slope reached zero
  Side side = Side::left;
  EventKind kind = EventKind::merge;
};

struct RunOptions {
  Model model = Model::slopes;
  IntegratorKind integrator = IntegratorKind::dopri5;
  double rtol = 1e-8;
  double atol = 0.0;  // 0: rtol times 1e-3 of the shortest initial slope length, at least eps times the mean slope
  double t_end = std::numeric_limits<double>::infinity();
  // Area model only: mean height of the initial surface above the floor, as a fraction of the
  // total length. Default: the experiment of section 4.2, 31 bead diameters of 0.5 mm in 300 mm.
  double bed_height_fraction = 31.0 * 0.5 / 300.0;
};

// Snapshot for trajectories: absolute peak positions and heights with stable heap ids (the index of
// the heap in the initial landscape).
struct Snapshot {
  double t = 0.0;
  std::vector<int> ids;
  std::vector<double> x, z, l, r;
};

struct RunResult {
  std::vector<MergeEvent> events;
  Landscape final_state;
  double t_final = 0.0;
  SolverStats stats;
  double wall_time_s = 0.0;
};

struct TrajectoryRequest {
  double every = 0.0;  // > 0: call observer at t = 0, every, 2 every, ... up to the end of the run
  std::function<void(const Snapshot&)> observer;
};

// Called after each event with the landscape it left behind.
using EventObserver = std::function<void(const MergeEvent&, const Landscape& after)>;

RunResult simulate(const Landscape& initial, const ModelParams& params, const RunOptions& options,
                   const TrajectoryRequest& trajectory = {}, const EventObserver& on_event = {});

std::string to_string(Side side);
std::string to_string(EventKind kind);

}  // namespace nvs::coarsen1d
