// Validation of the gas phase and its coupling to the particles (thesis sections 2.4-2.6; docs/gas.md)
// on textbook flows, each against an answer nobody here computed with the engine:
//   packed_bed    gas pushed through a fixed simple-cubic bed: pressure drop against Ergun's equation
//   fluidisation  a bed of glass beads under a stepped inflow: the pressure drop's plateau against
//                 the bed's weight, the break (u_mf) beside Ergun's
//   settling      one bead released in still air: terminal velocity against its drag law's
//   conservation  gas mass in a closed box with beads moving through it; momentum of gas and beads
//                 together in a periodic box without gravity
//   box_frame     the closed 5 x 5 x 50 mm box of section 2.6.4 shaken at 25 Hz, a = 10 mm, solved in
//                 its own frame: the gas at rest but for the column's compressible redistribution,
//                 grad p = rho (g - a_box)
//   channel       plane channel flow from a uniform inflow to an open outlet: the developed profile
//                 against Poiseuille's parabola (also the gas solver's speed for bench/gas-vs-openfoam)
#pragma once

#include <string>
#include <vector>

namespace nvs::validation {

struct PackedBedOptions {
  std::vector<double> velocities{0.02, 0.05, 0.1, 0.2, 0.4};  // superficial inflow, m/s
  double diameter = 1e-3;       // m: beads on a simple cubic lattice of this spacing (eps = 1 - pi/6)
  int layers = 12;              // bed height in beads (and cells)
  int empty_cells = 4;          // free cells below and above the bed
  double time_step = 1e-4;      // s
  int max_steps = 5000;         // per velocity
  double steady_tolerance = 1e-9;  // relative change of the pressure drop per step at steady state
};
struct PackedBedResult {
  std::vector<double> superficial_velocity, pressure_drop_per_length, ergun, rel_error;
  double porosity = 0.0;        // of the bed, from the mapped particle volumes
  double max_rel_error = 0.0;
  long long gas_steps = 0;
};
PackedBedResult validate_packed_bed(const PackedBedOptions& o);

struct FluidisationOptions {
  double width = 5e-3;          // m, square cross-section
  double height = 16e-3;        // m, the column
  int particles = 1380;         // 0.5 mm glass beads (chapter 3): a bed about 6 mm high
  double diameter = 0.5e-3, density = 2500.0;
  int levels = 10;              // inflow steps from u_max / levels to u_max
  double u_max_over_ergun = 2.0;  // u_max in units of Ergun's u_mf at the settled bed's porosity
  double settle_time = 0.06;    // s, before the first step
  double level_time = 0.05;     // s per level; the second half is averaged
  std::string closure = "ergun-wen-yu";
  unsigned threads = 1;
};
struct FluidisationResult {
  std::vector<double> superficial_velocity, pressure_drop, pressure_drop_over_weight;
  double bed_weight_per_area = 0.0;  // Pa, buoyant
  double porosity = 0.0;             // of the settled bed
  double u_mf = 0.0, u_mf_ergun = 0.0;  // m/s: where the fixed-bed curve meets the plateau; Ergun's
  double plateau_over_bed_weight = 0.0;
  long long particle_steps = 0;
};
// A bed of glass beads on the floor of a box, air blown in through the floor (an open top), the
// inflow raised in steps: the pressure drop across the bed against the superficial velocity.
FluidisationResult validate_fluidisation(const FluidisationOptions& o);

struct SettlingCase {
  std::string closure;
  double terminal_velocity = 0.0, expected = 0.0, rel_error = 0.0;
  double reynolds = 0.0;
};
struct SettlingOptions {
  double diameter = 50e-6, density = 2500.0;  // m, kg/m^3
  double cell = 5e-3;           // m: cells of 100 diameters, so the bead's own wake barely moves the gas at it
  double t_end = 0.25;          // s: about 13 relaxation times of the Stokes bead
  double time_step = 2e-5;      // s, particle; gas step 5 times this
  // two-way, or one-way: the still gas recorded without the bead over cycles of 100 gas steps and
  // replayed (dem_reference/coupling/gas_cycle.hpp)
  std::string coupling = "two-way";
};
std::vector<SettlingCase> validate_settling(const SettlingOptions& o, const std::vector<std::string>& closures);

struct ConservationOptions {
  long long gas_steps = 10000;  // for the mass; a tenth of this for the momentum
  int cells = 4;                // per axis
  int particles = 30;
  unsigned threads = 1;
};
struct ConservationResult {
  double gas_mass_rel_drift = 0.0;   // max |M(t) - M(0)| / M(0) over the run
  double momentum_rel_drift = 0.0;   // max |P(t) - P(0)| / |P(0)|, gas plus particles
  long long steps = 0;               // gas steps of the mass run
  long long momentum_steps = 0;
  double momentum_scale = 0.0;       // |P(0)|, kg m/s
  double momentum_exchanged = 0.0;   // |P_gas(end) - P_gas(0)| / |P(0)|: how much the gas took part
};
ConservationResult validate_gas_conservation(const ConservationOptions& o);

struct BoxFrameOptions {
  int nx = 5, ny = 5, nz = 20;
  double width = 5e-3, height = 50e-3;   // m
  double frequency = 25.0, amplitude = 10e-3;
  double time_step = 1e-4;
  int periods = 3;                        // the last one is measured
};
struct BoxFrameResult {
  double max_gas_speed = 0.0;             // m/s, over the last period
  double estimated_speed = 0.0;           // a omega^3 H^2 / (8 c^2): the column's redistribution
  double a_omega = 0.0;
  double max_pressure_gradient_rel_error = 0.0;  // |dp/dz - rho (g - a)_z| / (rho max|g - a|), and |dp/dx|, |dp/dy|
  long long gas_steps = 0;
  std::vector<double> time, speed, gradient_error;  // per step of the last period
};
BoxFrameResult validate_box_frame(const BoxFrameOptions& o);

struct ChannelOptions {
  int nx = 200, nz = 40;
  double length = 0.1, height = 0.01, depth = 1e-3;  // m
  double inflow = 0.05;                               // m/s
  double time_step = 1e-4;
  long long steps = 2000;
};
struct ChannelResult {
  double profile_rel_error = 0.0;   // at x = 3/4 L: max |u - u_Poiseuille| / u_max
  double developed_fraction = 0.0;  // simulated time over 0.25 H^2/nu (the profile's viscous time)
  double cell_steps_per_s = 0.0;
  double stepping_time_s = 0.0;
  long long cells = 0, steps = 0;
  double newton_iterations_per_step = 0.0;
  std::vector<double> z, u, u_poiseuille;
};
ChannelResult validate_channel(const ChannelOptions& o);

}  // namespace nvs::validation
