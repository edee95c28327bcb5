// Dormand-Prince 5(4) (Dormand and Prince 1980) with its FSAL stage, Hairer's fourth-order
// continuous extension and PI step-size control (Hairer, Norsett and Wanner, "Solving Ordinary
// Differential Equations I", 2nd ed., section II.4-II.6; the coefficients below are theirs),
// written for the coarsening models' many short merge intervals: the step size carries over from
// one interval to the next, the state shrinks in place, and merge roots are located on the dense
// output of the crossing slopes alone. The SUNDIALS and GSL integrators solve the same problem
// with general-purpose machinery whose per-step and per-restart overhead is about ten times the
// cost of this problem's right-hand side (docs/coarsen1d.md gives the measurement).
#include "stepping_integrator.hpp"

#include "common/error.hpp"
#include "root_bracket.hpp"


#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace nvs::coarsen1d {

namespace {

// Butcher tableau of DOPRI5.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784, a76 = 11.0 / 84;
// Difference between the fifth- and fourth-order weights: the local error estimate.
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                 e7 = -1.0 / 40;
// Continuous extension (dense output) weights.
constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                 d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                 d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;
// Step-size control as in Hairer's DOPRI5: PI controller with beta = 0.04.
constexpr double safety = 0.9, beta = 0.04, expo = 0.2 - 0.75 * beta;
constexpr double max_shrink = 5.0, max_growth = 10.0;
constexpr int max_attempts_per_step = 100;
constexpr double root_precision = 4.0 * std::numeric_limits<double>::epsilon();

class Dopri5Integrator final : public SteppingIntegrator {
 public:
  explicit Dopri5Integrator(double rtol) : rtol_(rtol) {}

  void begin(OdeSystem& system, double t0, const std::vector<double>& y0) override {
    system_ = &system;
    const std::size_t n = system.size();
    y_ = y0;
    for (auto* v : {&y_new_, &k1_, &k2_, &k3_, &k4_, &k5_, &k6_, &k7_, &stage_, &atol_, &y_root_}) v->resize(n);
    for (auto* v : {&r1_, &r2_, &r3_, &r4_, &r5_}) v->resize(n);
    for (std::size_t i = 0; i < n; ++i) atol_[i] = system.absolute_tolerance(i);
    g_old_.resize(system.root_count());
    g_new_.resize(system.root_count());
    t_ = t0;
    if (evaluate(y_, k1_) != 0) throw SolverError("nvs-dopri5: the initial state of an interval is outside the model's domain");
    if (!(h_ > 0.0)) h_ = initial_step(system.time_scale(y0.data()));
    facold_ = 1e-4;
    restart(t0, 1.0, y0);
    ++stats_.segments;
  }

  SolverStats stats() const override { return stats_; }

 protected:
  StepResult take_step(double) override {
    system_->roots(y_.data(), g_old_.data());
    ++stats_.root_evals;
    for (int attempt = 0;; ++attempt) {
      if (attempt >= max_attempts_per_step || !(h_ > 0.0) || t_ + h_ == t_) {
        throw SolverError("nvs-dopri5: step size underflow at t = " + std::to_string(t_) + " (h = " + std::to_string(h_) + ")");
      }
      const double h = h_;
      const double err = attempt_step(h);
      if (err <= 1.0) {
        const double fac11 = std::pow(std::max(err, 1e-300), expo);
        double fac = fac11 / std::pow(facold_, beta);
        fac = std::clamp(fac / safety, 1.0 / max_growth, max_shrink);
        facold_ = std::max(err, 1e-4);
        prepare_dense_output(h);
        t_old_ = t_;
        h_old_ = h;
        t_ += h;
        std::swap(y_, y_new_);
        std::swap(k1_, k7_);
        h_ = h / fac;
        ++stats_.steps;
        return check_roots();
      }
      const double fac11 = std::pow(err, expo);
      h_ = h / std::min(max_shrink, fac11 / safety);
    }
  }

  void interpolate(double t, std::vector<double>& y) override {
    const double theta = (t - t_old_) / h_old_;
    y.resize(y_.size());
    dense(theta, y.data());
  }

  const double* step_state() const override { return y_root_.data(); }
  std::size_t state_size() const override { return y_.size(); }

 private:
  int evaluate(const std::vector<double>& y, std::vector<double>& dydt) {
    ++stats_.rhs_evals;
    return system_->rhs(y.data(), dydt.data());
  }

  // One trial step of size h from (t_, y_); returns the scaled error norm (infinite if a stage
  // left the model's domain).
  double attempt_step(double h) {
    const std::size_t n = y_.size();
    auto stage = [&](std::vector<double>& k, auto&& combine) {
      for (std::size_t i = 0; i < n; ++i) stage_[i] = y_[i] + h * combine(i);
      return evaluate(stage_, k) == 0;
    };
    const bool ok = stage(k2_, [&](std::size_t i) { return a21 * k1_[i]; }) &&
                    stage(k3_, [&](std::size_t i) { return a31 * k1_[i] + a32 * k2_[i]; }) &&
                    stage(k4_, [&](std::size_t i) { return a41 * k1_[i] + a42 * k2_[i] + a43 * k3_[i]; }) &&
                    stage(k5_, [&](std::size_t i) { return a51 * k1_[i] + a52 * k2_[i] + a53 * k3_[i] + a54 * k4_[i]; }) &&
                    stage(k6_, [&](std::size_t i) {
                      return a61 * k1_[i] + a62 * k2_[i] + a63 * k3_[i] + a64 * k4_[i] + a65 * k5_[i];
                    });
    if (!ok) return std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      y_new_[i] = y_[i] + h * (a71 * k1_[i] + a73 * k3_[i] + a74 * k4_[i] + a75 * k5_[i] + a76 * k6_[i]);
    }
    if (evaluate(y_new_, k7_) != 0) return std::numeric_limits<double>::infinity();
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double error = h * (e1 * k1_[i] + e3 * k3_[i] + e4 * k4_[i] + e5 * k5_[i] + e6 * k6_[i] + e7 * k7_[i]);
      const double scale = atol_[i] + rtol_ * std::max(std::abs(y_[i]), std::abs(y_new_[i]));
      sum += (error / scale) * (error / scale);
    }
    return std::sqrt(sum / static_cast<double>(n));
  }

  void prepare_dense_output(double h) {
    for (std::size_t i = 0; i < y_.size(); ++i) {
      const double dy = y_new_[i] - y_[i];
      const double bspl = h * k1_[i] - dy;
      r1_[i] = y_[i];
      r2_[i] = dy;
      r3_[i] = bspl;
      r4_[i] = dy - h * k7_[i] - bspl;
      r5_[i] = h * (d1 * k1_[i] + d3 * k3_[i] + d4 * k4_[i] + d5 * k5_[i] + d6 * k6_[i] + d7 * k7_[i]);
    }
  }

  double dense_component(std::size_t i, double theta) const {
    const double rest = 1.0 - theta;
    return r1_[i] + theta * (r2_[i] + rest * (r3_[i] + theta * (r4_[i] + rest * r5_[i])));
  }

  void dense(double theta, double* y) const {
    for (std::size_t i = 0; i < y_.size(); ++i) y[i] = dense_component(i, theta);
  }

  struct RootSearch {
    Dopri5Integrator* self;
    std::vector<int> candidates;
    std::vector<double>& y;  // scratch: dense output of the whole state
    std::vector<double>& g;  // scratch: root functions there
  };

  // Smallest candidate root function at theta, from the dense output.
  static double smallest_root_function(double theta, void* params) {
    auto* search = static_cast<RootSearch*>(params);
    auto* self = search->self;
    double smallest = std::numeric_limits<double>::infinity();
    bool all_direct = true;
    for (int k : search->candidates) {
      const int component = self->system_->root_component(static_cast<std::size_t>(k));
      if (component < 0) {
        all_direct = false;
        break;
      }
      smallest = std::min(smallest, self->dense_component(static_cast<std::size_t>(component), theta));
    }
    if (all_direct) return smallest;
    self->dense(theta, search->y.data());
    self->system_->roots(search->y.data(), search->g.data());
    smallest = std::numeric_limits<double>::infinity();
    for (int k : search->candidates) smallest = std::min(smallest, search->g[static_cast<std::size_t>(k)]);
    return smallest;
  }

  StepResult check_roots() {
    StepResult result;
    result.t = t_;
    result.t_internal = t_;
    system_->roots(y_.data(), g_new_.data());
    ++stats_.root_evals;
    RootSearch search{this, {}, root_y_, root_g_};
    for (std::size_t k = 0; k < g_new_.size(); ++k) {
      if (g_old_[k] > 0.0 && g_new_[k] <= 0.0) search.candidates.push_back(static_cast<int>(k));
    }
    if (search.candidates.empty()) return result;
    search.y.resize(y_.size());
    search.g.resize(g_new_.size());
    gsl_function function{smallest_root_function, &search};
    const double hi = bracket_root_from_above(
        function, 0.0, 1.0, root_precision * (std::abs(t_old_) + std::abs(h_old_)) / std::abs(h_old_));
    dense(hi, y_root_.data());
    if (hi == 1.0) y_root_ = y_;
    system_->roots(y_root_.data(), search.g.data());
    result.root = true;
    result.t = hi == 1.0 ? t_ : t_old_ + hi * h_old_;
    for (int k : search.candidates) {
      if (search.g[static_cast<std::size_t>(k)] <= 0.0) result.roots_found.push_back(k);
    }
    return result;
  }

  // First step from the interval's time scale, refined by Hairer's rule on the derivative sizes.
  double initial_step(double time_scale) {
    double d0 = 0.0, d1_norm = 0.0;
    for (std::size_t i = 0; i < y_.size(); ++i) {
      const double scale = atol_[i] + rtol_ * std::abs(y_[i]);
      d0 += (y_[i] / scale) * (y_[i] / scale);
      d1_norm += (k1_[i] / scale) * (k1_[i] / scale);
    }
    const double guess = (d0 <= 1e-10 || d1_norm <= 1e-10) ? 1e-6 * time_scale : 0.01 * std::sqrt(d0 / d1_norm);
    return std::min(guess, 0.1 * time_scale);
  }

  double rtol_;
  OdeSystem* system_ = nullptr;
  std::vector<double> y_, y_new_, k1_, k2_, k3_, k4_, k5_, k6_, k7_, stage_, atol_, y_root_;
  std::vector<double> r1_, r2_, r3_, r4_, r5_;
  std::vector<double> g_old_, g_new_, root_y_, root_g_;
  double t_ = 0.0, t_old_ = 0.0, h_old_ = 1.0, h_ = 0.0, facold_ = 1e-4;
  SolverStats stats_;
};

}  // namespace

std::unique_ptr<Integrator> make_dopri5_integrator(double rtol) { return std::make_unique<Dopri5Integrator>(rtol); }

}  // namespace nvs::coarsen1d
