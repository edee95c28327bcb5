// Validation of the DEM engine against theory (thesis section 2.3 and chapter 6;
// docs/design.md sections 8 and 9), each case a small scene built here and run by the engine exactly
// as `nvs dem run` would:
//   restitution      head-on impacts, particle-particle and particle-wall, against the input e_n;
//                    an oblique sticking impact against e_t
//   rolling          a sphere rolling down an incline against a = (5/7) g sin(theta)
//   energy           a settled dense bed in a closed box under gravity, then run without damping or
//                    friction: drift of the total energy (potential measured from the floor)
//   chladni_gravity  particles on the resonating plate (Gamma < 1, no particle-particle contacts)
//                    against chladni_theory's cycle-averaged prediction (thesis Fig. 6.5)
#pragma once

#include "dem_reference/particles.hpp"

#include <vector>

namespace nvs::validation {

struct RestitutionResult {
  double e_input = 0.0;
  double e_particle_particle = 0.0, e_particle_wall = 0.0;
  double e_t_input = 0.0, e_t_measured = 0.0;
  double steps_per_contact = 0.0;
  double max_overlap_fraction = 0.0;
};
// steps_per_contact: time steps per contact duration (the engine's default is 50).
RestitutionResult validate_restitution(double e_n, double e_t, double steps_per_contact);

struct RollingResult {
  double angle_deg = 0.0;
  double a_measured = 0.0, a_theory = 0.0;
  double slip_velocity = 0.0;  // contact-point speed relative to the plane at the end (rolling: ~0)
};
RollingResult validate_rolling(double angle_deg, double steps_per_contact);

struct EnergyResult {
  long long steps = 0;
  std::size_t particles = 0;
  double relative_drift = 0.0;     // max |E(t) - E(0)| / E(0) at 100 sampled times
  double drift_of_kinetic = 0.0;   // the same change relative to the initial kinetic + stored energy
  double final_relative_change = 0.0;
  double time_step = 0.0;
  long long contacts_settled = 0;  // of the settled bed
  long long contacts_at_end = 0;
};
EnergyResult validate_energy(long long steps, std::size_t particles, double steps_per_contact, unsigned threads);

struct ChladniGravityOptions {
  int grid = 15;                  // grid x grid particles on the upper-right quarter
  double t_end = 5.0;             // s
  double steps_per_contact = 50.0;
  double impact_speed = 1.0;      // m/s: sets k_n with a 5 % largest overlap
  unsigned threads = 1;
  bool full_theory = false;       // compare with the un-averaged small-slope equations instead
};
struct ChladniGravityPoint {
  double x0, y0, x_dem, y_dem, x_theory, y_theory;
};
struct ChladniGravityResult {
  std::vector<ChladniGravityPoint> points;
  double rms_error_m = 0.0, max_error_m = 0.0, mean_displacement_m = 0.0;
  double k_n = 0.0, time_step = 0.0;
  long long steps = 0;
  double dem_time_s = 0.0, theory_time_s = 0.0;
  double max_overlap_fraction = 0.0;
};
ChladniGravityResult validate_chladni_gravity(const ChladniGravityOptions& options);

}  // namespace nvs::validation
