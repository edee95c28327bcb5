#include "chladni_theory/trajectory_prediction.hpp"

#include "chladni_theory/averaged_acceleration.hpp"
#include "common/error.hpp"
#include "common/gsl_errors.hpp"
#include "common/number_format.hpp"
#include "common/sundials_support.hpp"
#include "common/thread_pool.hpp"

#include <cvode/cvode.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>

namespace nvs::chladni {

namespace {

constexpr long max_steps = 50'000'000;
// First step: a small fraction of the vibration period, which the full method must resolve.
constexpr double first_step_fraction = 1e-3;

struct Particle {
  const PlateMode* mode;
  PredictMethod method;
  long long rhs_evaluations = 0;
};

// State (x, y, vx, vy).
void particle_rhs(Particle& p, double t, const double* s, double* ds) {
  ++p.rhs_evaluations;
  const Acceleration acc = p.method == PredictMethod::averaged ? averaged_acceleration(*p.mode, s[0], s[1])
                                                                : instantaneous_acceleration(*p.mode, s[0], s[1], t);
  ds[0] = s[2];
  ds[1] = s[3];
  ds[2] = acc.ax;
  ds[3] = acc.ay;
}

int gsl_rhs(double t, const double s[], double ds[], void* params) {
  particle_rhs(*static_cast<Particle*>(params), t, s, ds);
  return GSL_SUCCESS;
}

int cvode_rhs(sunrealtype t, N_Vector s, N_Vector ds, void* user) {
  particle_rhs(*static_cast<Particle*>(user), t, N_VGetArrayPointer(s), N_VGetArrayPointer(ds));
  return 0;
}

std::array<double, 4> absolute_scales(const PlateMode& mode, double t_end) {
  const double L = std::max(mode.Lx, mode.Ly);
  return {L, L, L / t_end, L / t_end};
}

long integrate_gsl(Particle& particle, std::array<double, 4>& state, const PredictOptions& options) {
  gsl_odeiv2_system system{&gsl_rhs, nullptr, 4, &particle};
  const std::array<double, 4> scales = absolute_scales(*particle.mode, options.t_end);
  std::unique_ptr<gsl_odeiv2_driver, decltype(&gsl_odeiv2_driver_free)> driver(
      require_gsl_allocation(gsl_odeiv2_driver_alloc_scaled_new(&system, gsl_odeiv2_step_rk8pd, first_step_fraction / particle.mode->f,
                                                                options.rtol, options.rtol, 1.0, 0.0, scales.data()),
                             "trajectory: GSL rk8pd driver"),
      &gsl_odeiv2_driver_free);
  require_gsl_success(gsl_odeiv2_driver_set_nmax(driver.get(), max_steps), "trajectory: GSL rk8pd step limit");
  double t = 0.0;
  const int status = gsl_odeiv2_driver_apply(driver.get(), &t, options.t_end, state.data());
  if (status != GSL_SUCCESS) {
    throw SolverError("trajectory from (" + format_double(state[0]) + ", " + format_double(state[1]) +
                      "): GSL rk8pd stopped at t = " + format_double(t) + " (" + gsl_strerror(status) + ")");
  }
  return static_cast<long>(driver->n);
}

long integrate_cvode(Particle& particle, std::array<double, 4>& state, const PredictOptions& options) {
  SundialsContext context;
  SerialVector y(4, context.get()), atol(4, context.get());
  const std::array<double, 4> scales = absolute_scales(*particle.mode, options.t_end);
  for (int i = 0; i < 4; ++i) {
    y.data()[i] = state[static_cast<std::size_t>(i)];
    atol.data()[i] = options.rtol * scales[static_cast<std::size_t>(i)];
  }
  void* memory = check_created(CVodeCreate(CV_ADAMS, context.get()), "CVodeCreate");
  std::unique_ptr<void, void (*)(void*)> memory_guard(memory, [](void* m) { CVodeFree(&m); });
  SUNNonlinearSolver nls = check_created(SUNNonlinSol_FixedPoint(y.get(), 0, context.get()), "SUNNonlinSol_FixedPoint");
  std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, int (*)(SUNNonlinearSolver)> nls_guard(nls, &SUNNonlinSolFree);
  check_sundials(CVodeInit(memory, cvode_rhs, 0.0, y.get()), "CVodeInit");
  check_sundials(CVodeSetUserData(memory, &particle), "CVodeSetUserData");
  check_sundials(CVodeSVtolerances(memory, options.rtol, atol.get()), "CVodeSVtolerances");
  check_sundials(CVodeSetNonlinearSolver(memory, nls), "CVodeSetNonlinearSolver");
  check_sundials(CVodeSetMaxNumSteps(memory, max_steps), "CVodeSetMaxNumSteps");
  check_sundials(CVodeSetInitStep(memory, first_step_fraction / particle.mode->f), "CVodeSetInitStep");
  check_sundials(CVodeSetStopTime(memory, options.t_end), "CVodeSetStopTime");
  double t = 0.0;
  const int flag = CVode(memory, options.t_end, y.get(), &t, CV_NORMAL);
  if (flag < 0) {
    throw SolverError("trajectory from (" + format_double(state[0]) + ", " + format_double(state[1]) +
                      "): CVODE stopped at t = " + format_double(t) + " with flag " + std::to_string(flag));
  }
  long steps = 0;
  check_sundials(CVodeGetNumSteps(memory, &steps), "CVodeGetNumSteps");
  for (int i = 0; i < 4; ++i) state[static_cast<std::size_t>(i)] = y.data()[i];
  return steps;
}

}  // namespace

PredictMethod parse_predict_method(std::string_view text, std::string_view option) {
  if (text == "averaged") return PredictMethod::averaged;
  if (text == "full") return PredictMethod::full;
  throw InputError(std::string(option) + " = " + std::string(text) + ": must be averaged or full");
}

TrajectoryIntegrator parse_trajectory_integrator(std::string_view text, std::string_view option) {
  if (text == "gsl-rk8pd") return TrajectoryIntegrator::gsl_rk8pd;
  if (text == "cvode-adams") return TrajectoryIntegrator::cvode_adams;
  throw InputError(std::string(option) + " = " + std::string(text) + ": must be gsl-rk8pd or cvode-adams");
}

std::string to_string(PredictMethod method) { return method == PredictMethod::averaged ? "averaged" : "full"; }

std::string to_string(TrajectoryIntegrator integrator) {
  return integrator == TrajectoryIntegrator::gsl_rk8pd ? "gsl-rk8pd" : "cvode-adams";
}

void validate_start_points(const PlateMode& mode, const std::vector<StartPoint>& starts, std::string_view where) {
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const auto& s = starts[i];
    if (!(s.x >= 0.0 && s.x <= mode.Lx && s.y >= 0.0 && s.y <= mode.Ly)) {
      throw InputError(std::string(where) + ": start point " + std::to_string(i + 1) + " (" + format_double(s.x) + ", " +
                       format_double(s.y) + ") lies off the plate [0, " + format_double(mode.Lx) + "] x [0, " +
                       format_double(mode.Ly) + "]");
    }
  }
}

std::vector<StartPoint> grid_start_points(const PlateMode& mode, int n, bool upper_right_quarter) {
  if (n < 1) throw InputError("--grid = " + std::to_string(n) + ": needs at least 1 point per side");
  const double x0 = upper_right_quarter ? 0.5 * mode.Lx : 0.0, y0 = upper_right_quarter ? 0.5 * mode.Ly : 0.0;
  const double dx = (mode.Lx - x0) / n, dy = (mode.Ly - y0) / n;
  std::vector<StartPoint> points;
  points.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) points.push_back({x0 + (i + 0.5) * dx, y0 + (j + 0.5) * dy});
  }
  return points;
}

Prediction predict_positions(const PlateMode& mode, const std::vector<StartPoint>& starts, const PredictOptions& options) {
  if (!std::isfinite(options.t_end) || options.t_end <= 0.0) {
    throw InputError("--t = " + format_double(options.t_end) + ": must be positive and finite");
  }
  if (!std::isfinite(options.rtol) || options.rtol <= 0.0 || options.rtol >= 1.0) {
    throw InputError("--rtol = " + format_double(options.rtol) + ": must lie in (0, 1)");
  }
  Prediction result;
  result.positions.resize(starts.size());
  std::vector<long long> steps(starts.size()), evaluations(starts.size());
  parallel_for(starts.size(), resolve_thread_count(options.threads), [&](std::size_t i, unsigned) {
    Particle particle{&mode, options.method};
    std::array<double, 4> state{starts[i].x, starts[i].y, 0.0, 0.0};
    steps[i] = options.integrator == TrajectoryIntegrator::gsl_rk8pd ? integrate_gsl(particle, state, options)
                                                                     : integrate_cvode(particle, state, options);
    evaluations[i] = particle.rhs_evaluations;
    result.positions[i] = {starts[i].x, starts[i].y, state[0], state[1]};
  });
  for (std::size_t i = 0; i < starts.size(); ++i) {
    result.steps += steps[i];
    result.rhs_evaluations += evaluations[i];
  }
  return result;
}

}  // namespace nvs::chladni
