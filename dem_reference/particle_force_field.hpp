// The seam through which a field acting on every particle (the gas: drag and pressure gradient)
// enters the DEM step. The step's body force on particle i is m_i g_eff(t) (gravity, and in a
// box's frame minus the box's acceleration) plus the field's force on it; the field is updated
// every steps_per_update() steps, before that step's force pass, from where the particles are, and
// its forces are read-only during the (threaded) pass. The forces are held per particle in the
// engine's order (reordered with the particles), so the trajectory is the same on any number of
// threads. The engine lends the field its worker threads for the update; a field that uses them
// must give the same result on any number of them.
#pragma once

#include "dem_reference/vec3.hpp"

#include <cstddef>
#include <vector>

namespace nvs {
class WorkerTeam;
}

namespace nvs::dem {

struct ParticleSnapshot {
  std::vector<Vec3> position, velocity;  // at the step (the velocity predicted at the step)
  std::vector<double> radius;
};

class ParticleForceField {
 public:
  virtual ~ParticleForceField() = default;
  virtual long long steps_per_update() const = 0;
  // Writes the force on each particle (N) to act from time t until the next update. With
  // `advance`, the field's own state is first brought from t - steps_per_update() dt to t under the
  // body acceleration g at t (taken at the new time level, like the pressure, so that a gas at rest
  // in a shaken box balances it at once); without, it is taken as it is (the first step of a run).
  virtual void update(const ParticleSnapshot& particles, double t, const Vec3& g, bool advance, std::vector<Vec3>& force) = 0;
  // The field's own state as numbers, for a checkpoint, and back (InputError when they do not fit
  // this field); a restart from them continues bit for bit.
  virtual std::vector<double> saved_state() const = 0;
  virtual void restore_state(const std::vector<double>& values) = 0;
  // The engine's worker threads, for update() (null: run on the calling thread); they outlive the field's use.
  virtual void share_threads(WorkerTeam*) {}
};

}  // namespace nvs::dem
