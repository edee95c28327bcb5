// Work-precision study of the trajectory predictions (trajectory_prediction.hpp): an n x n grid of
// start points on the upper-right quarter of the thesis's plate (PlateMode's defaults: 2x2 mode,
// 0.62 m, 50 Hz, Gamma = 0.91, 5 s), under the averaged and the full equations, by both
// integrators at rtol 1e-3 ... 1e-11. The error is the largest position error against a reference
// at rtol 1e-13 by gsl-rk8pd; the same reference by cvode-adams is compared with it, bounding the
// reference's own error.
#pragma once

#include "chladni_theory/trajectory_prediction.hpp"

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace nvs::chladni {

struct TrajectoryPrecisionRow {
  PredictMethod method = PredictMethod::averaged;
  TrajectoryIntegrator integrator = TrajectoryIntegrator::gsl_rk8pd;
  double rtol = 0.0;
  double max_position_error_m = 0.0;
  double wall_time_s = 0.0;
  long long steps = 0;
  long long rhs_evaluations = 0;
};

struct TrajectoryPrecision {
  std::vector<TrajectoryPrecisionRow> rows;
  // Per method (to_string), the largest distance between the rk8pd and cvode-adams references (m).
  std::map<std::string, double> reference_disagreement_m;
  std::size_t particles = 0;
};

// `grid` points per side; `threads` as PredictOptions::threads (0: all).
TrajectoryPrecision trajectory_work_precision(int grid, unsigned threads);

}  // namespace nvs::chladni
