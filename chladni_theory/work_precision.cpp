// trajectory_work_precision (work_precision.hpp): the predictions' position error against cost.
#include "chladni_theory/work_precision.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace nvs::chladni {

namespace {

constexpr double reference_rtol = 1e-13;
constexpr int loosest_exponent = 3, tightest_exponent = 11;

double max_position_error(const Prediction& a, const Prediction& b) {
  double largest = 0.0;
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    largest = std::max(largest, std::hypot(a.positions[i].x - b.positions[i].x, a.positions[i].y - b.positions[i].y));
  }
  return largest;
}

}  // namespace

TrajectoryPrecision trajectory_work_precision(int grid, unsigned threads) {
  const PlateMode mode;  // the thesis's Fig. 6.5 set-up
  const auto starts = grid_start_points(mode, grid, true);
  TrajectoryPrecision result;
  result.particles = starts.size();
  for (PredictMethod method : {PredictMethod::averaged, PredictMethod::full}) {
    PredictOptions base;
    base.method = method;
    base.threads = threads;
    base.rtol = reference_rtol;
    const Prediction reference = predict_positions(mode, starts, base);
    PredictOptions second = base;
    second.integrator = TrajectoryIntegrator::cvode_adams;
    result.reference_disagreement_m[to_string(method)] = max_position_error(reference, predict_positions(mode, starts, second));
    for (TrajectoryIntegrator integrator : {TrajectoryIntegrator::gsl_rk8pd, TrajectoryIntegrator::cvode_adams}) {
      for (int e = loosest_exponent; e <= tightest_exponent; ++e) {
        PredictOptions options = base;
        options.integrator = integrator;
        options.rtol = std::pow(10.0, -e);
        const auto t0 = std::chrono::steady_clock::now();
        const Prediction p = predict_positions(mode, starts, options);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        result.rows.push_back({method, integrator, options.rtol, max_position_error(p, reference), wall, p.steps,
                               p.rhs_evaluations});
      }
    }
  }
  return result;
}

}  // namespace nvs::chladni
