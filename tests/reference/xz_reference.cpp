// Peak form of the 1D coarsening model (thesis section 4.4), integrated directly:
//   dx_i/dt = C (l_i - r_i) / (l_i^2 + r_i^2)                                  (eq. 4.1)
//   dz_i/dt = tan(alpha) (l_i - r_i) / (l_i + r_i) dx_i/dt                     (eq. 4.2)
//   xv_i = (x_i + x_{i+1})/2 - (z_{i+1} - z_i) / (2 tan alpha),                (eq. 4.3, sign
//   l_i = x_i - xv_{i-1},  r_i = xv_i - x_i.                                     corrected)
// Ring: heap N is heap 0 shifted by L. Walls: a mirror heap beyond each wall, which by eq. 4.3
// pins the wall valleys at x = 0 and x = L; an end heap whose outer slope reaches zero moves onto
// its wall and stops (a wall heap). When a slope reaches zero its heap's peak is deleted and eq. 4.3
// between the surviving neighbours extends their slopes over it.
// Method: the state between events is the displacement (u_i, w_i) of each peak from its position
// at the start of the interval, so that the slopes are formed as l_i = l_i(start) + (exact
// differences of displacements), without the cancellation of subtracting absolute positions.
// GSL odeiv2 Prince-Dormand 8(9) with adaptive steps; after each accepted step the slopes are
// checked for a sign change, and the earliest crossing is located by Brent's method on the length
// of a single 8th-order step from the last accepted state.
#include "reference/xz_reference.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace nvs::reference {
namespace {

using coarsen1d::Boundary;

// The heaps of one interval between events: slopes and peaks at its start, heap ids and wall-heap
// flags. The integrated state is y = (u_0, w_0, u_1, w_1, ...), the peaks' displacements since.
struct Interval {
  const coarsen1d::ModelParams* params = nullptr;
  double length = 0.0;  // ring circumference or distance between the walls
  std::vector<double> l0, r0, x0, z0;
  std::vector<int> ids;
  bool left_wall_heap = false, right_wall_heap = false;

  int n() const { return static_cast<int>(l0.size()); }
  bool ring() const { return params->boundary == Boundary::periodic; }
  bool is_wall_heap(int k) const {
    return (k == 0 && left_wall_heap) || (k == n() - 1 && right_wall_heap);
  }

  // Slope lengths of the displaced peaks by eq. 4.3. Between peaks k and k+1 the valley moves by
  // (u_k + u_{k+1})/2 - (w_{k+1} - w_k)/(2 tan alpha); a wall valley does not move.
  void slopes(const double* y, std::vector<double>& l, std::vector<double>& r) const {
    const double half_cot = 0.5 / params->tan_alpha;
    const int m = n();
    l.resize(m);
    r.resize(m);
    for (int k = 0; k < m; ++k) {
      if (!ring() && k == m - 1) {
        r[k] = r0[k] - y[2 * k];
        continue;
      }
      const int next = (k + 1) % m;  // on the ring heap m is heap 0 shifted by the circumference
      const double du = y[2 * next] - y[2 * k];
      const double dw = y[2 * next + 1] - y[2 * k + 1];
      r[k] = r0[k] + 0.5 * du - half_cot * dw;
      l[next] = l0[next] + 0.5 * du + half_cot * dw;
    }
    if (!ring()) l[0] = l0[0] + y[0];
  }

  // eq. 4.1-4.2, zero for a wall heap; GSL_EDOM outside the model's domain (a moving heap with
  // l + r <= 0).
  int rhs(const double* y, double* dydt) const {
    std::vector<double> l, r;
    slopes(y, l, r);
    for (int k = 0; k < n(); ++k) {
      dydt[2 * k] = dydt[2 * k + 1] = 0.0;
      if (is_wall_heap(k)) continue;
      if (l[k] + r[k] <= 0.0) return GSL_EDOM;
      const double dx = params->C * (l[k] - r[k]) / (l[k] * l[k] + r[k] * r[k]);
      dydt[2 * k] = dx;
      dydt[2 * k + 1] = params->tan_alpha * (l[k] - r[k]) / (l[k] + r[k]) * dx;
    }
    return GSL_SUCCESS;
  }

  // Slope 2k is l_k, 2k+1 is r_k; a wall heap's outer slope is zero for good and watched no more.
  bool watched(int slope) const {
    const int k = slope / 2;
    const bool left = slope % 2 == 0;
    return !(left ? (k == 0 && left_wall_heap) : (k == n() - 1 && right_wall_heap));
  }
};

int gsl_rhs(double /*t*/, const double y[], double dydt[], void* interval) {
  return static_cast<const Interval*>(interval)->rhs(y, dydt);
}

struct StepFree {
  void operator()(gsl_odeiv2_step* s) const { gsl_odeiv2_step_free(s); }
};
struct ControlFree {
  void operator()(gsl_odeiv2_control* c) const { gsl_odeiv2_control_free(c); }
};
struct EvolveFree {
  void operator()(gsl_odeiv2_evolve* e) const { gsl_odeiv2_evolve_free(e); }
};
struct RootFree {
  void operator()(gsl_root_fsolver* s) const { gsl_root_fsolver_free(s); }
};

// With GSL's handler off (tests/test_main.cpp) a failure is only its status: a reference that
// went on past one would be trusted by the tests.
void require_success(int status, const char* what) {
  if (status != GSL_SUCCESS) throw std::runtime_error(std::string("xz_reference: ") + what + ": " + gsl_strerror(status));
}

// Slope `slope` after one step of length t - t_prev from the accepted state y_prev.
struct Probe {
  gsl_odeiv2_step* step;
  gsl_odeiv2_system* system;
  const Interval* interval;
  double t_prev;
  const std::vector<double>* y_prev;
  int slope;
  std::vector<double> y, yerr, l, r;

  void state_at(double t) {
    y = *y_prev;
    yerr.resize(y.size());
    require_success(gsl_odeiv2_step_reset(step), "step reset while locating a merge");
    if (gsl_odeiv2_step_apply(step, t_prev, t - t_prev, y.data(), yerr.data(), nullptr, nullptr, system) !=
        GSL_SUCCESS) {
      throw std::runtime_error("xz_reference: step failed while locating a merge");
    }
  }
  double value(double t) {
    state_at(t);
    interval->slopes(y.data(), l, r);
    return slope % 2 == 0 ? l[slope / 2] : r[slope / 2];
  }
};

double probe_value(double t, void* probe) { return static_cast<Probe*>(probe)->value(t); }

// Root of the probe's slope in (t_lo, t_hi], where it is positive at t_lo and not at t_hi.
double locate_root(Probe& probe, double t_lo, double t_hi) {
  if (probe.value(t_hi) == 0.0) return t_hi;
  std::unique_ptr<gsl_root_fsolver, RootFree> solver(gsl_root_fsolver_alloc(gsl_root_fsolver_brent));
  if (!solver) throw std::runtime_error("xz_reference: no Brent root solver from GSL");
  gsl_function f{&probe_value, &probe};
  require_success(gsl_root_fsolver_set(solver.get(), &f, t_lo, t_hi), "Brent bracket of a merge");
  for (int iteration = 0; iteration < 200; ++iteration) {
    require_success(gsl_root_fsolver_iterate(solver.get()), "Brent iteration on a merge");
    const double lo = gsl_root_fsolver_x_lower(solver.get());
    const double hi = gsl_root_fsolver_x_upper(solver.get());
    if (gsl_root_test_interval(lo, hi, 2.0 * DBL_EPSILON * std::abs(t_hi), 2.0 * DBL_EPSILON) == GSL_SUCCESS) break;
  }
  return gsl_root_fsolver_root(solver.get());
}

}  // namespace

XzResult integrate_peak_form(const coarsen1d::Landscape& initial, const coarsen1d::ModelParams& params,
                             double tol, double t_end) {
  const int n_initial = static_cast<int>(initial.l.size());
  if (n_initial == 0 || initial.r.size() != initial.l.size() || initial.left_wall_heap || initial.right_wall_heap) {
    throw std::invalid_argument("xz_reference: need equally many l and r, at least one heap, no wall heaps");
  }
  for (int k = 0; k < n_initial; ++k) {
    if (!(initial.l[k] > 0.0 && initial.r[k] > 0.0 && std::isfinite(initial.l[k] + initial.r[k]))) {
      throw std::invalid_argument("xz_reference: heap " + std::to_string(k) + " has a slope that is not positive");
    }
  }
  const bool walls = params.boundary == Boundary::walls;

  // Peaks from the slope lengths, first valley at x = 0, z = 0.
  Interval iv;
  iv.params = &params;
  iv.l0 = initial.l;
  iv.r0 = initial.r;
  double x = 0.0, z = 0.0;
  for (int k = 0; k < n_initial; ++k) {
    x += initial.l[k];
    z += params.tan_alpha * initial.l[k];
    iv.x0.push_back(x);
    iv.z0.push_back(z);
    iv.ids.push_back(k);
    x += initial.r[k];
    z -= params.tan_alpha * initial.r[k];
  }
  iv.length = x;

  XzResult result;
  double t = 0.0;
  std::vector<double> y, l, r;
  for (;;) {
    const int n = iv.n();
    const bool all_wall_heaps = walls && (n == 1 ? iv.left_wall_heap || iv.right_wall_heap
                                                 : n == 2 && iv.left_wall_heap && iv.right_wall_heap);
    if ((!walls && n == 1) || all_wall_heaps || t >= t_end) break;

    // Absolute tolerance: tol times the shortest slope now present, so that every slope, down to
    // the near-degenerate ones, carries the same relative accuracy.
    double shortest = iv.length;
    for (int s = 0; s < 2 * n; ++s) {
      const double len = s % 2 == 0 ? iv.l0[s / 2] : iv.r0[s / 2];
      if (iv.watched(s)) shortest = std::min(shortest, len);
    }
    const auto dim = static_cast<std::size_t>(2 * n);
    gsl_odeiv2_system system{&gsl_rhs, nullptr, dim, &iv};
    std::unique_ptr<gsl_odeiv2_step, StepFree> step(gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, dim));
    std::unique_ptr<gsl_odeiv2_step, StepFree> probe_step(gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, dim));
    std::unique_ptr<gsl_odeiv2_control, ControlFree> control(
        gsl_odeiv2_control_standard_new(tol * shortest, tol, 1.0, 0.0));
    std::unique_ptr<gsl_odeiv2_evolve, EvolveFree> evolve(gsl_odeiv2_evolve_alloc(dim));
    if (!step || !probe_step || !control || !evolve) throw std::runtime_error("xz_reference: no odeiv2 objects from GSL");

    y.assign(dim, 0.0);
    double h = 1e-3 * shortest * shortest / params.C;
    const double t_stop = std::isfinite(t_end) ? t_end : DBL_MAX;
    int hit = -1;
    double t_hit = 0.0;
    while (hit < 0 && t < t_stop) {
      const std::vector<double> y_prev = y;
      const double t_prev = t;
      if (gsl_odeiv2_evolve_apply(evolve.get(), control.get(), step.get(), &system, &t, t_stop, &h, y.data()) !=
          GSL_SUCCESS) {
        throw std::runtime_error("xz_reference: integration failed at t = " + std::to_string(t));
      }
      iv.slopes(y.data(), l, r);
      Probe probe{probe_step.get(), &system, &iv, t_prev, &y_prev, 0, {}, {}, {}, {}};
      for (int s = 0; s < 2 * n; ++s) {
        const double len = s % 2 == 0 ? l[s / 2] : r[s / 2];
        if (!iv.watched(s) || len > 0.0) continue;
        probe.slope = s;
        const double root = locate_root(probe, t_prev, t);
        if (hit < 0 || root < t_hit) {
          hit = s;
          t_hit = root;
        }
      }
      if (hit >= 0) {
        probe.state_at(t_hit);
        y = probe.y;
        t = t_hit;
      }
    }

    // Peaks and slopes at the end of the interval.
    iv.slopes(y.data(), l, r);
    for (int k = 0; k < n; ++k) {
      iv.x0[k] += y[2 * k];
      iv.z0[k] += y[2 * k + 1];
    }
    iv.l0 = l;
    iv.r0 = r;
    if (hit < 0) break;  // reached t_end

    const int k = hit / 2;
    const bool left = hit % 2 == 0;
    const bool wall_event = walls && ((left && k == 0) || (!left && k == n - 1));
    result.events.push_back({t, n, k, left ? "left" : "right", wall_event ? "wall" : "merge"});
    if (wall_event) {
      // The apex slides along its inner slope onto the wall (the residual is round-off).
      const double residual = left ? l[k] : r[k];
      iv.z0[k] += params.tan_alpha * residual;
      if (left) {
        iv.x0[k] = 0.0;
        iv.r0[k] += residual;
        iv.l0[k] = 0.0;
        iv.left_wall_heap = true;
      } else {
        iv.x0[k] = iv.length;
        iv.l0[k] += residual;
        iv.r0[k] = 0.0;
        iv.right_wall_heap = true;
      }
      continue;
    }
    // Delete peak k. Eq. 4.3 between its neighbours p and q gives r_p + r_k and l_k + l_q; with
    // walls, a neighbourless side ends at the wall valley, so the surviving slope spans to it.
    const int p = (k + n - 1) % n;
    const int q = (k + 1) % n;
    if (walls && k == 0) {
      iv.l0[q] += l[k] + r[k];
      iv.left_wall_heap = false;
    } else if (walls && k == n - 1) {
      iv.r0[p] += l[k] + r[k];
      iv.right_wall_heap = false;
    } else {
      iv.r0[p] += r[k];
      iv.l0[q] += l[k];
    }
    for (auto* v : {&iv.l0, &iv.r0, &iv.x0, &iv.z0}) v->erase(v->begin() + k);
    iv.ids.erase(iv.ids.begin() + k);
  }

  result.final_state.l = iv.l0;
  result.final_state.r = iv.r0;
  result.final_state.left_wall_heap = iv.left_wall_heap;
  result.final_state.right_wall_heap = iv.right_wall_heap;
  result.final_ids = iv.ids;
  result.final_x = iv.x0;
  result.final_z = iv.z0;
  return result;
}

}  // namespace nvs::reference
