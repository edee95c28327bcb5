// One-way coupling's gas (thesis section 5.2): the gas is computed without particles (porosity 1,
// no drag) from rest at t = 0 under its body acceleration g(t), cycle after cycle of the drive's
// period T, until it repeats, and that last cycle is kept and replayed for the particles at every
// later cycle. The particles feel it (drag, pressure gradient) but give nothing back, as chapter 5
// does for a dilute cloud over a resonating plate, where the beads barely move the air.
// Levels are the gas time levels t = n dt (dt the gas step, T = M dt exactly); level n mod M of the
// kept cycle stands for every t = n dt. The cycle repeats when, over its M levels, the largest
// change of a face velocity from the cycle before is at most `tolerance` times the largest gas
// speed of the whole recording, and the largest change of the pressure at most `tolerance` times
// its largest departure from the reference pressure in the recording (a change of 0 counts as 0: a
// gas at rest). The recording's scales, not the cycle's own: a transient that dies away towards
// rest changes by the same fraction of itself every cycle.
// Outputs: the kept levels, the cycles it took and the last cycle-to-cycle change.
#pragma once

#include "dem_reference/gas/gas_solver.hpp"

#include <functional>
#include <vector>

namespace nvs::dem::coupling {

struct GasCycleSettings {
  double period = 0.0;           // s, a whole number of gas steps
  double gas_time_step = 0.0;    // s
  double tolerance = 1e-3;       // the change at which the cycle counts as repeating
  int max_cycles = 50;
  std::function<Vec3(double)> body_acceleration;  // g(t) in the grid's frame
};

class GasCycle {
 public:
  // Records the cycle with `gas` (particle-free: porosity 1 and no drag on its fields), leaving
  // `gas` at the end of it. InputError when T is not a whole number of gas steps; SolverError when
  // the gas does not repeat within max_cycles (with the last change) or a gas step fails.
  GasCycle(gas::GasSolver& gas, const GasCycleSettings& settings);

  // Writes the level standing for time t (the nearest gas level) into gas's pressure, density and
  // velocities, with their ghosts.
  void load(double t, gas::GasSolver& gas) const;

  long long levels() const { return static_cast<long long>(levels_.size()); }
  int cycles() const { return cycles_; }    // cycles computed, the kept one included
  double change() const { return change_; }  // the kept cycle's change from the one before
  double seconds() const { return seconds_; }

 private:
  long long level_of(double t) const;
  GasCycleSettings settings_;
  std::vector<std::vector<double>> levels_;  // per level: the pressure, then each axis's velocities
  int cycles_ = 0;
  double change_ = 0.0, seconds_ = 0.0;
};

}  // namespace nvs::dem::coupling
