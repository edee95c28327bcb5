// Where particles released at rest on the resonating plate are after a time T (thesis Fig. 6.5):
//   averaged: x'' = <a_x>(x, y), y'' = <a_y>(x, y) (eq. 6.6 in 2D, docs/design.md section 7.2);
//   full:     x'' = a_x(x, y, t), y'' = a_y(x, y, t), the un-averaged small-slope eq. 6.3-6.5 with the
//             particle's position varying within each cycle (the oscillating plate resolved).
// Each particle is an independent 4-unknown ODE, integrated by GSL's rk8pd driver or by SUNDIALS
// CVODE (Adams, fixed-point), spread over threads; the result does not depend on the thread count.
// Valid only for Gamma < 1 (the caller checks, see plate_mode.hpp).
#pragma once

#include "chladni_theory/plate_mode.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace nvs::chladni {

enum class PredictMethod { averaged, full };
enum class TrajectoryIntegrator { gsl_rk8pd, cvode_adams };

PredictMethod parse_predict_method(std::string_view text, std::string_view option);
TrajectoryIntegrator parse_trajectory_integrator(std::string_view text, std::string_view option);
std::string to_string(PredictMethod method);
std::string to_string(TrajectoryIntegrator integrator);

struct PredictOptions {
  PredictMethod method = PredictMethod::averaged;
  TrajectoryIntegrator integrator = TrajectoryIntegrator::gsl_rk8pd;
  double t_end = 5.0;   // s
  double rtol = 1e-10;  // relative tolerance; absolute: rtol Lx on positions, rtol Lx / t_end on velocities
  unsigned threads = 0; // 0: all hardware threads
};

struct StartPoint {
  double x = 0.0, y = 0.0;
};

struct PredictedPosition {
  double x0 = 0.0, y0 = 0.0, x = 0.0, y = 0.0;
};

struct Prediction {
  std::vector<PredictedPosition> positions;
  long long steps = 0;
  long long rhs_evaluations = 0;
};

// InputError unless every start point lies on the plate; `where` names their source.
void validate_start_points(const PlateMode& mode, const std::vector<StartPoint>& starts, std::string_view where);

// n x n points at the centres of a uniform n x n subdivision of the upper-right quarter
// (Lx/2, Lx) x (Ly/2, Ly), or of the whole plate. Row-major, x fastest.
std::vector<StartPoint> grid_start_points(const PlateMode& mode, int n, bool upper_right_quarter);

Prediction predict_positions(const PlateMode& mode, const std::vector<StartPoint>& starts, const PredictOptions& options);

}  // namespace nvs::chladni
