// SUNDIALS ARKODE ERKStep with the explicit Dormand-Prince 5(4) pair, the classical non-stiff
// comparison method for the work-precision study; merges are ARKODE roots of the slope lengths,
// and output comes from ARKODE's dense-output interpolant.
#include "stepping_integrator.hpp"
#include "common/sundials_support.hpp"

#include <arkode/arkode_erkstep.h>

#include <algorithm>
#include <cstdlib>
#include <memory>

namespace nvs::coarsen1d {

namespace {

class ArkodeErkIntegrator final : public SteppingIntegrator {
 public:
  explicit ArkodeErkIntegrator(double rtol) : rtol_(rtol) {}
  ~ArkodeErkIntegrator() override { release(); }
  ArkodeErkIntegrator(const ArkodeErkIntegrator&) = delete;
  ArkodeErkIntegrator& operator=(const ArkodeErkIntegrator&) = delete;

  void begin(OdeSystem& system, double t0, const std::vector<double>& y0) override {
    release();
    system_ = &system;
    const std::size_t n = system.size();
    y_ = SerialVector(n, context_.get());
    atol_ = SerialVector(n, context_.get());
    out_ = SerialVector(n, context_.get());
    std::copy(y0.begin(), y0.end(), y_.data());
    for (std::size_t i = 0; i < n; ++i) atol_.data()[i] = system.absolute_tolerance(i);
    memory_ = check_created(ERKStepCreate(rhs_callback, t0, y_.get(), context_.get()), "ERKStepCreate");
    check_sundials(ERKStepSetTableNum(memory_, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
    check_sundials(ERKStepSetUserData(memory_, this), "ERKStepSetUserData");
    check_sundials(ERKStepSVtolerances(memory_, rtol_, atol_.get()), "ERKStepSVtolerances");
    const int roots = static_cast<int>(system.root_count());
    if (roots > 0) {
      check_sundials(ERKStepRootInit(memory_, roots, root_callback), "ERKStepRootInit");
      std::vector<int> direction(system.root_count(), -1);
      check_sundials(ERKStepSetRootDirection(memory_, direction.data()), "ERKStepSetRootDirection");
      check_sundials(ERKStepSetNoInactiveRootWarn(memory_), "ERKStepSetNoInactiveRootWarn");
    }
    restart(t0, system.time_scale(y0.data()), y0);
    ++finished_.segments;
  }

  SolverStats stats() const override {
    SolverStats total = finished_;
    total.steps += live_.steps;
    total.rhs_evals += live_.rhs_evals;
    total.root_evals += live_.root_evals;
    return total;
  }

 protected:
  StepResult take_step(double tout) override {
    StepResult result;
    const int flag = ERKStepEvolve(memory_, tout, y_.get(), &result.t, ARK_ONE_STEP);
    if (flag < 0) {
      char* name = ERKStepGetReturnFlagName(flag);
      const std::string text = name ? name : "unknown";
      free(name);
      throw SolverError("ARKODE ERK failed: " + text + " (" + std::to_string(flag) + ")");
    }
    collect_stats();
    result.t_internal = result.t;
    if (flag == ARK_ROOT_RETURN) {
      std::vector<int> info(system_->root_count());
      check_sundials(ERKStepGetRootInfo(memory_, info.data()), "ERKStepGetRootInfo");
      for (std::size_t k = 0; k < info.size(); ++k) {
        if (info[k] != 0) result.roots_found.push_back(static_cast<int>(k));
      }
      result.root = true;
      check_sundials(ERKStepGetCurrentTime(memory_, &result.t_internal), "ERKStepGetCurrentTime");
    }
    return result;
  }

  void interpolate(double t, std::vector<double>& y) override {
    check_sundials(ERKStepGetDky(memory_, t, 0, out_.get()), "ERKStepGetDky");
    y.assign(out_.data(), out_.data() + system_->size());
  }

  const double* step_state() const override { return y_.data(); }
  std::size_t state_size() const override { return system_->size(); }

 private:
  static int rhs_callback(double, N_Vector y, N_Vector ydot, void* user) {
    return static_cast<ArkodeErkIntegrator*>(user)->system_->rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  }

  static int root_callback(double, N_Vector y, double* g, void* user) {
    static_cast<ArkodeErkIntegrator*>(user)->system_->roots(N_VGetArrayPointer(y), g);
    return 0;
  }

  void collect_stats() {
    long value = 0;
    if (ERKStepGetNumSteps(memory_, &value) >= 0) live_.steps = value;
    if (ERKStepGetNumRhsEvals(memory_, &value) >= 0) live_.rhs_evals = value;
    if (ERKStepGetNumGEvals(memory_, &value) >= 0) live_.root_evals = value;
  }

  void release() {
    if (memory_) {
      collect_stats();
      finished_.steps += live_.steps;
      finished_.rhs_evals += live_.rhs_evals;
      finished_.root_evals += live_.root_evals;
      live_ = {};
      ERKStepFree(&memory_);
    }
  }

  double rtol_;
  SundialsContext context_;
  OdeSystem* system_ = nullptr;
  SerialVector y_, atol_, out_;
  void* memory_ = nullptr;
  SolverStats finished_, live_;
};

}  // namespace

std::unique_ptr<Integrator> make_arkode_integrator(double rtol) {
  return std::make_unique<ArkodeErkIntegrator>(rtol);
}

}  // namespace nvs::coarsen1d
