// SUNDIALS CVODE for the coarsening models: variable-order BDF with Newton iteration on the
// analytic band Jacobian of eq. 4.4-4.5 (band linear solver, two bands either side; on the ring,
// whose wrap-around lies outside the band, the full Jacobian in a dense matrix up to 49 heaps), or
// Adams-Moulton with fixed-point iteration (no Jacobian). Merges are CVODE roots of the slope
// lengths, direction decreasing only. Each merge interval is a fresh CVODE problem, since the
// number of unknowns changes at every merge.
#include "stepping_integrator.hpp"
#include "common/sundials_support.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace nvs::coarsen1d {

namespace {

// Steps are capped at this fraction of the system's characteristic time, so that BDF does not
// damp the physical instability of near-symmetric states by stepping far beyond its growth time.
constexpr double max_step_fraction = 0.1;

// Largest system given a dense Newton matrix when the band would be inexact (ring).
constexpr std::size_t dense_limit = 100;

class CvodeIntegrator final : public SteppingIntegrator {
 public:
  CvodeIntegrator(bool bdf, double rtol) : bdf_(bdf), rtol_(rtol) {}
  ~CvodeIntegrator() override { release(); }
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  void begin(OdeSystem& system, double t0, const std::vector<double>& y0) override {
    release();
    system_ = &system;
    const std::size_t n = system.size();
    y_ = SerialVector(n, context_.get());
    atol_ = SerialVector(n, context_.get());
    out_ = SerialVector(n, context_.get());
    std::copy(y0.begin(), y0.end(), y_.data());
    for (std::size_t i = 0; i < n; ++i) atol_.data()[i] = system.absolute_tolerance(i);
    memory_ = check_created(CVodeCreate(bdf_ ? CV_BDF : CV_ADAMS, context_.get()), "CVodeCreate");
    check_sundials(CVodeInit(memory_, rhs_callback, t0, y_.get()), "CVodeInit");
    check_sundials(CVodeSetUserData(memory_, this), "CVodeSetUserData");
    check_sundials(CVodeSVtolerances(memory_, rtol_, atol_.get()), "CVodeSVtolerances");
    const double max_step = max_step_fraction * system.characteristic_time();
    if (std::isfinite(max_step) && max_step > 0.0) check_sundials(CVodeSetMaxStep(memory_, max_step), "CVodeSetMaxStep");
    const int roots = static_cast<int>(system.root_count());
    if (roots > 0) {
      check_sundials(CVodeRootInit(memory_, roots, root_callback), "CVodeRootInit");
      std::vector<int> direction(system.root_count(), -1);
      check_sundials(CVodeSetRootDirection(memory_, direction.data()), "CVodeSetRootDirection");
      // A slope exactly zero at t0 is not a new event: the driver has applied every merge whose
      // slope was not positive before restarting.
      check_sundials(CVodeSetNoInactiveRootWarn(memory_), "CVodeSetNoInactiveRootWarn");
    }
    if (bdf_) {
      const int last = static_cast<int>(n) - 1;
      upper_ = std::min(system.upper_bandwidth(), last);
      lower_ = std::min(system.lower_bandwidth(), last);
      // On the ring the wrap-around couples the first heap to the last: the band is then only an
      // approximate Newton matrix, whose corrections no longer conserve sum l and sum r exactly.
      // Up to dense_limit unknowns the full Jacobian goes into a dense matrix instead.
      dense_ = !system.band_is_exact() && n <= dense_limit;
      if (dense_) {
        const auto size = static_cast<sunindextype>(n);
        matrix_ = check_created(SUNDenseMatrix(size, size, context_.get()), "SUNDenseMatrix");
        linear_solver_ = check_created(SUNLinSol_Dense(y_.get(), matrix_, context_.get()), "SUNLinSol_Dense");
      } else {
        matrix_ = check_created(SUNBandMatrix(static_cast<sunindextype>(n), upper_, lower_, context_.get()), "SUNBandMatrix");
        linear_solver_ = check_created(SUNLinSol_Band(y_.get(), matrix_, context_.get()), "SUNLinSol_Band");
      }
      check_sundials(CVodeSetLinearSolver(memory_, linear_solver_, matrix_), "CVodeSetLinearSolver");
      if (system.jacobian(y0.data(), entries_)) {
        check_sundials(CVodeSetJacFn(memory_, jacobian_callback), "CVodeSetJacFn");
      }
      // The model conserves sum l and sum r, and a Newton correction with the Jacobian's zero
      // column sums keeps them exactly, unless CVODE rescales it for a changed gamma.
      check_sundials(CVodeSetLinearSolutionScaling(memory_, SUNFALSE), "CVodeSetLinearSolutionScaling");
      // Where the Newton matrix is only approximate (the band on large rings), or the Jacobian's
      // column sums are lost to rounding (entries ~ C/u^2 for slopes u near 1e-11), CVODE's
      // projection puts each step back onto the invariants.
      if (system.invariant_correction(y0.data(), out_.data())) {
        check_sundials(CVodeSetProjFn(memory_, projection_callback), "CVodeSetProjFn");
        check_sundials(CVodeSetProjErrEst(memory_, SUNFALSE), "CVodeSetProjErrEst");
      }
    } else {
      nonlinear_solver_ = check_created(SUNNonlinSol_FixedPoint(y_.get(), 0, context_.get()), "SUNNonlinSol_FixedPoint");
      check_sundials(CVodeSetNonlinearSolver(memory_, nonlinear_solver_), "CVodeSetNonlinearSolver");
    }
    restart(t0, system.time_scale(y0.data()), y0);
    ++finished_.segments;
  }

  SolverStats stats() const override {
    SolverStats total = finished_;
    total.steps += live_.steps;
    total.rhs_evals += live_.rhs_evals;
    total.jacobian_evals += live_.jacobian_evals;
    total.newton_iterations += live_.newton_iterations;
    total.root_evals += live_.root_evals;
    return total;
  }

 protected:
  StepResult take_step(double tout) override {
    StepResult result;
    const int flag = CVode(memory_, tout, y_.get(), &result.t, CV_ONE_STEP);
    if (flag < 0) {
      throw SolverError(std::string("CVODE (") + (bdf_ ? "BDF" : "Adams") + ") failed: " + flag_name(flag) +
                        " (" + std::to_string(flag) + ")");
    }
    collect_stats();
    result.t_internal = result.t;
    if (flag == CV_ROOT_RETURN) {
      std::vector<int> info(system_->root_count());
      check_sundials(CVodeGetRootInfo(memory_, info.data()), "CVodeGetRootInfo");
      for (std::size_t k = 0; k < info.size(); ++k) {
        if (info[k] != 0) result.roots_found.push_back(static_cast<int>(k));
      }
      result.root = true;
      check_sundials(CVodeGetCurrentTime(memory_, &result.t_internal), "CVodeGetCurrentTime");
    }
    return result;
  }

  void interpolate(double t, std::vector<double>& y) override {
    check_sundials(CVodeGetDky(memory_, t, 0, out_.get()), "CVodeGetDky");
    y.assign(out_.data(), out_.data() + system_->size());
  }

  const double* step_state() const override { return y_.data(); }
  std::size_t state_size() const override { return system_->size(); }

 private:
  static std::string flag_name(int flag) {
    char* name = CVodeGetReturnFlagName(flag);
    std::string text = name ? name : "unknown";
    free(name);
    return text;
  }

  static int rhs_callback(double, N_Vector y, N_Vector ydot, void* user) {
    return static_cast<CvodeIntegrator*>(user)->system_->rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  }

  static int root_callback(double, N_Vector y, double* g, void* user) {
    static_cast<CvodeIntegrator*>(user)->system_->roots(N_VGetArrayPointer(y), g);
    return 0;
  }

  static int projection_callback(double, N_Vector y, N_Vector correction, double, N_Vector, void* user) {
    static_cast<CvodeIntegrator*>(user)->system_->invariant_correction(N_VGetArrayPointer(y),
                                                                        N_VGetArrayPointer(correction));
    return 0;
  }

  static int jacobian_callback(double, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    SUNMatZero(J);
    self->system_->jacobian(N_VGetArrayPointer(y), self->entries_);
    for (const auto& e : self->entries_) {
      if (self->dense_) {
        SM_ELEMENT_D(J, e.row, e.col) += e.value;
      } else if (e.col - e.row <= self->upper_ && e.row - e.col <= self->lower_) {
        SM_ELEMENT_B(J, e.row, e.col) += e.value;
      }
    }
    return 0;
  }

  void collect_stats() {
    long value = 0;
    if (CVodeGetNumSteps(memory_, &value) >= 0) live_.steps = value;
    if (CVodeGetNumRhsEvals(memory_, &value) >= 0) live_.rhs_evals = value;
    if (CVodeGetNumNonlinSolvIters(memory_, &value) >= 0) live_.newton_iterations = value;
    if (CVodeGetNumGEvals(memory_, &value) >= 0) live_.root_evals = value;
    if (bdf_ && CVodeGetNumJacEvals(memory_, &value) >= 0) live_.jacobian_evals = value;
  }

  void release() {
    if (memory_) {
      collect_stats();
      finished_.steps += live_.steps;
      finished_.rhs_evals += live_.rhs_evals;
      finished_.jacobian_evals += live_.jacobian_evals;
      finished_.newton_iterations += live_.newton_iterations;
      finished_.root_evals += live_.root_evals;
      live_ = {};
      CVodeFree(&memory_);
    }
    if (linear_solver_) SUNLinSolFree(linear_solver_);
    if (matrix_) SUNMatDestroy(matrix_);
    if (nonlinear_solver_) SUNNonlinSolFree(nonlinear_solver_);
    linear_solver_ = nullptr;
    matrix_ = nullptr;
    nonlinear_solver_ = nullptr;
  }

  bool bdf_;
  double rtol_;
  SundialsContext context_;
  OdeSystem* system_ = nullptr;
  SerialVector y_, atol_, out_;
  void* memory_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  SUNNonlinearSolver nonlinear_solver_ = nullptr;
  std::vector<JacobianEntry> entries_;
  int upper_ = 0, lower_ = 0;
  bool dense_ = false;
  SolverStats finished_, live_;
};

}  // namespace

std::unique_ptr<Integrator> make_cvode_integrator(bool bdf, double rtol) {
  return std::make_unique<CvodeIntegrator>(bdf, rtol);
}

}  // namespace nvs::coarsen1d
