// Stiff and extreme cases of the 1D slope model (nvs::coarsen1d::simulate, docs/design.md section 4),
// each against an independent expectation, with every integrator where the case allows (L = 1, C = 1
// unless stated):
// (1) all slopes equal (ring and walls, N = 5): f(u, u) = 0 exactly, so no event and the final state
//     equals the initial one bit for bit at t_end = 10. A 1e-10 perturbation of one slope (ring N = 4,
//     walls N = 5) must merge: linearising eq. 4.4-4.5 about slopes a gives growth rates of at most
//     C / a^2, so the first event comes no earlier than half the linear estimate (a^2/C) ln(a/eps)
//     and, per docs/design.md section 4.2, no later than 3 x 0.4 L^2/C.
// (2) N = 1: on the ring stationary (f(l, r) - f(l, r) = 0). Between walls with l0 != r0: exactly one
//     wall event on the shorter slope at the analytic time of dl/dt = C (2l - L)/(l^2 + (L - l)^2):
//     with u0 = 2 l0 - L, t = [(L^2 - u0^2)/2 + L^2 ln(L/|u0|)] / (4C); 1e-8 relative at rtol 1e-10.
// (3) N = 2 on the ring: one merge, at the time given by the 4-dimensional slope ODE written out
//     below, integrated with GSL rk8pd at 1e-14 and the zero of the first vanishing slope located by
//     bisection on the end time; 1e-8 relative at rtol 1e-10.
// (4) C = 0: nothing moves, no event, state bit for bit unchanged.
// (5) mirror-symmetric ring (a,b),(b,a),(a,b),(b,a): the valleys between heaps 3 | 0 and 1 | 2 close at
//     the same instant, so two merges at one time (1e-12 relative), applied left to right in state
//     order: heap 0 left (of 4), then the former heap 1, now heap 0 of 3, right.
// (6) a heap with both slopes 1e-9 of the others, whose neighbours move towards it, disappears first
//     (long before any other heap could move), the run finishes, total length conserved to 1e-12.
// (7) drawn ring landscapes (normal sigma = 0.01 with N0 = 100 and uniform N0 = 10,000 with the
//     default integrator, uniform N0 = 500 with every integrator): one heap left after N0 - 1 merges,
//     one heap fewer at each, total length conserved to 1e-12 relative (docs/design.md section 4.2,
//     issue 2).
// (8) t_end = 1e6, far beyond the last event: the same events as without t_end, t_final = t_end.
// (9) the merge bracket (root_bracket.hpp) on a function exactly zero at its upper end, and on one whose
//     values change when evaluated again (as the area model's do), returns a point where it is not
//     positive instead of GSL's abort on "endpoints do not straddle y=0" (which ended area ensembles).
// (10) a slope of 1e-30 beside slopes near 0.1 (a fuzz input that hung every integrator): it decays
//     only exponentially (f(u, v) ~ -C u / v^2) and is pushed through zero by its neighbour's flux,
//     whose round-off is of order eps C / 0.1. The default absolute tolerance stops at the round-off
//     floor eps x mean slope, so the run ends in a bounded number of steps, the tiny slope merging
//     first with length conserved; an explicit tolerance below the floor is refused, naming both.
#include "coarsen1d/initial_states.hpp"
#include "coarsen1d/root_bracket.hpp"
#include "coarsen1d/simulate.hpp"

#include <catch2/catch.hpp>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace nvs::coarsen1d;

constexpr double length_conservation = 1e-12;

Landscape landscape_of(std::vector<double> l, std::vector<double> r) {
  Landscape landscape;
  landscape.l = std::move(l);
  landscape.r = std::move(r);
  return landscape;
}

ModelParams params_for(Boundary boundary, double C = 1.0) {
  ModelParams params;
  params.C = C;
  params.boundary = boundary;
  return params;
}

std::string case_name(Boundary boundary, IntegratorKind integrator) {
  return to_string(boundary) + ", " + to_string(integrator);
}

RunOptions options_for(IntegratorKind integrator, double rtol = 1e-10) {
  RunOptions options;
  options.integrator = integrator;
  options.rtol = rtol;
  return options;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](double x, double y) {
           return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
         });
}

void require_relative(double got, double expected, double tolerance) {
  const double relative = std::abs(got - expected) / std::abs(expected);
  INFO(std::setprecision(17) << "got " << got << ", expected " << expected << ", relative difference " << relative
                             << ", allowed " << tolerance);
  REQUIRE(relative <= tolerance);
}

// Every event is a merge, one heap fewer each time, down to one heap; total length conserved.
void require_full_coarsening(const Landscape& initial, const RunResult& result) {
  const auto n0 = static_cast<int>(initial.size());
  REQUIRE(result.final_state.size() == 1);
  REQUIRE(static_cast<int>(result.events.size()) == n0 - 1);
  for (std::size_t k = 0; k < result.events.size(); ++k) {
    const MergeEvent& e = result.events[k];
    REQUIRE(e.n_before == n0 - static_cast<int>(k));
    REQUIRE(e.kind == EventKind::merge);
    REQUIRE(e.heap >= 0);
    REQUIRE(e.heap < e.n_before);
    if (k > 0) REQUIRE(e.time >= result.events[k - 1].time);
  }
  require_relative(result.final_state.total_length(), initial.total_length(), length_conservation);
}

// Independent N = 2 ring: y = (l0, r0, l1, r1), eq. 4.4-4.5 with l_{-1} = l_1 and r_2 = r_0.
int ring2_rhs(double, const double y[], double dydt[], void* parameters) {
  const double C = *static_cast<const double*>(parameters);
  auto f = [C](double u, double v) { return C * u * (u - v) / ((u * u + v * v) * (u + v)); };
  dydt[0] = f(y[0], y[1]) - f(y[2], y[3]);
  dydt[1] = f(y[1], y[0]) - f(y[3], y[2]);
  dydt[2] = f(y[2], y[3]) - f(y[0], y[1]);
  dydt[3] = f(y[3], y[2]) - f(y[1], y[0]);
  return GSL_SUCCESS;
}

struct Ring2Merge {
  double time = 0.0;
  int slope = 0;  // index into (l0, r0, l1, r1) of the slope that reaches zero
};

// Marches in steps of `scan` until a slope is negative, then bisects the end time, integrating from
// the last scan point each time.
Ring2Merge ring2_merge(const std::vector<double>& y0, double C) {
  constexpr double scan = 1e-3;
  constexpr double abs_tol = 1e-16, rel_tol = 1e-14;
  gsl_odeiv2_system system{ring2_rhs, nullptr, 4, &C};
  const std::unique_ptr<gsl_odeiv2_driver, decltype(&gsl_odeiv2_driver_free)> driver(
      gsl_odeiv2_driver_alloc_y_new(&system, gsl_odeiv2_step_rk8pd, 1e-6, abs_tol, rel_tol), gsl_odeiv2_driver_free);
  auto integrate = [&](double t0, const std::vector<double>& from, double t1) {
    std::vector<double> y = from;
    double t = t0;
    gsl_odeiv2_driver_reset(driver.get());
    REQUIRE(gsl_odeiv2_driver_apply(driver.get(), &t, t1, y.data()) == GSL_SUCCESS);
    return y;
  };
  auto min_slope = [](const std::vector<double>& y) { return *std::min_element(y.begin(), y.end()); };
  double t_lo = 0.0;
  std::vector<double> y_lo = y0;
  for (std::vector<double> next = integrate(t_lo, y_lo, t_lo + scan); min_slope(next) > 0.0;
       next = integrate(t_lo, y_lo, t_lo + scan)) {
    y_lo = next;
    t_lo += scan;
    REQUIRE(t_lo < 100.0);
  }
  double lo = t_lo, hi = t_lo + scan;
  while (hi - lo > 1e-16 * hi) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (min_slope(integrate(t_lo, y_lo, mid)) > 0.0 ? lo : hi) = mid;
  }
  const std::vector<double> y_end = integrate(t_lo, y_lo, hi);
  return {0.5 * (lo + hi), static_cast<int>(std::min_element(y_end.begin(), y_end.end()) - y_end.begin())};
}

}  // namespace

TEST_CASE("all slopes equal: no event, state unchanged bit for bit", "[coarsen1d][edge]") {
  for (Boundary boundary : {Boundary::periodic, Boundary::walls}) {
    for (IntegratorKind integrator : all_integrators()) DYNAMIC_SECTION(case_name(boundary, integrator)) {
      const Landscape initial = landscape_of(std::vector<double>(5, 0.1), std::vector<double>(5, 0.1));
      RunOptions options = options_for(integrator);
      options.t_end = 10.0;
      const RunResult result = simulate(initial, params_for(boundary), options);
      REQUIRE(result.events.empty());
      REQUIRE(same_bits(result.final_state.l, initial.l));
      REQUIRE(same_bits(result.final_state.r, initial.r));
      REQUIRE(result.t_final == 10.0);
    }
  }
}

TEST_CASE("equal slopes perturbed by 1e-10 merge within a few 0.4 L^2/C", "[coarsen1d][edge]") {
  constexpr double eps = 1e-10;
  struct Case {
    Boundary boundary;
    Landscape landscape;
    double a;  // unperturbed slope length
  };
  // Ring: l0 + eps, l1 - eps keeps sum l = sum r; walls: one slope alone.
  std::vector<double> ring_l(4, 0.125), walls_l(5, 0.1);
  ring_l[0] += eps;
  ring_l[1] -= eps;
  walls_l[0] += eps;
  const std::vector<Case> cases{{Boundary::periodic, landscape_of(ring_l, std::vector<double>(4, 0.125)), 0.125},
                                {Boundary::walls, landscape_of(walls_l, std::vector<double>(5, 0.1)), 0.1}};
  for (const Case& c : cases) {
    for (IntegratorKind integrator : all_integrators()) DYNAMIC_SECTION(case_name(c.boundary, integrator)) {
      const RunResult result = simulate(c.landscape, params_for(c.boundary), options_for(integrator, 1e-8));
      REQUIRE(!result.events.empty());
      const double linear_estimate = c.a * c.a * std::log(c.a / eps);
      INFO("first event at t = " << result.events.front().time << ", linear estimate " << linear_estimate);
      REQUIRE(result.events.front().time > 0.5 * linear_estimate);
      REQUIRE(result.events.front().time < 3 * 0.4);
      require_relative(result.final_state.total_length(), c.landscape.total_length(), length_conservation);
    }
  }
}

TEST_CASE("one heap on the ring is stationary", "[coarsen1d][edge]") {
  for (IntegratorKind integrator : all_integrators()) DYNAMIC_SECTION(to_string(integrator)) {
    const Landscape initial = landscape_of({0.5}, {0.5});
    RunOptions options = options_for(integrator);
    options.t_end = 10.0;
    const RunResult result = simulate(initial, params_for(Boundary::periodic), options);
    REQUIRE(result.events.empty());
    REQUIRE(same_bits(result.final_state.l, initial.l));
    REQUIRE(same_bits(result.final_state.r, initial.r));
    REQUIRE(result.t_final == 10.0);
  }
}

TEST_CASE("one heap between walls: one wall event at the analytic time", "[coarsen1d][edge]") {
  constexpr double L = 1.0, C = 0.7;
  for (const double l0 : {0.3, 0.8}) {
    const double u0 = 2.0 * l0 - L;
    const double exact = (0.5 * (L * L - u0 * u0) + L * L * std::log(L / std::abs(u0))) / (4.0 * C);
    const Side shorter = l0 < L - l0 ? Side::left : Side::right;
    for (IntegratorKind integrator : all_integrators())
      DYNAMIC_SECTION("l0 = " << l0 << ", " << to_string(integrator)) {
      const Landscape initial = landscape_of({l0}, {L - l0});
      const RunResult result = simulate(initial, params_for(Boundary::walls, C), options_for(integrator));
      REQUIRE(result.events.size() == 1);
      const MergeEvent& e = result.events.front();
      REQUIRE(e.kind == EventKind::wall);
      REQUIRE(e.side == shorter);
      REQUIRE(e.n_before == 1);
      REQUIRE(e.heap == 0);
      require_relative(e.time, exact, 1e-8);
      REQUIRE(result.final_state.size() == 1);
      require_relative(result.final_state.total_length(), L, length_conservation);
    }
  }
}

TEST_CASE("two heaps on the ring: one merge at the time of the hand-written 4-d ODE", "[coarsen1d][edge]") {
  constexpr double C = 1.3;
  const Landscape initial = landscape_of({0.31, 0.19}, {0.22, 0.28});
  const Ring2Merge expected = ring2_merge({initial.l[0], initial.r[0], initial.l[1], initial.r[1]}, C);
  for (IntegratorKind integrator : all_integrators()) DYNAMIC_SECTION(to_string(integrator)) {
    const RunResult result = simulate(initial, params_for(Boundary::periodic, C), options_for(integrator));
    REQUIRE(result.events.size() == 1);
    const MergeEvent& e = result.events.front();
    REQUIRE(e.kind == EventKind::merge);
    REQUIRE(e.n_before == 2);
    REQUIRE(e.heap == expected.slope / 2);
    REQUIRE(e.side == (expected.slope % 2 == 0 ? Side::left : Side::right));
    require_relative(e.time, expected.time, 1e-8);
    REQUIRE(result.final_state.size() == 1);
    require_relative(result.final_state.total_length(), initial.total_length(), length_conservation);
  }
}

TEST_CASE("C = 0: no motion, no events", "[coarsen1d][edge]") {
  for (Boundary boundary : {Boundary::periodic, Boundary::walls}) {
    for (IntegratorKind integrator : all_integrators()) DYNAMIC_SECTION(case_name(boundary, integrator)) {
      const Landscape initial = landscape_of({0.05, 0.2, 0.25}, {0.15, 0.3, 0.05});
      RunOptions options = options_for(integrator);
      options.t_end = 10.0;
      const RunResult result = simulate(initial, params_for(boundary, 0.0), options);
      REQUIRE(result.events.empty());
      REQUIRE(same_bits(result.final_state.l, initial.l));
      REQUIRE(same_bits(result.final_state.r, initial.r));
      REQUIRE(result.t_final == 10.0);
    }
  }
}

TEST_CASE("mirror-symmetric ring: two merges at one instant, left to right", "[coarsen1d][edge]") {
  constexpr double a = 0.1, b = 0.15;
  const Landscape initial = landscape_of({a, b, a, b}, {b, a, b, a});
  for (IntegratorKind integrator : all_integrators()) DYNAMIC_SECTION(to_string(integrator)) {
    const RunResult result = simulate(initial, params_for(Boundary::periodic), options_for(integrator));
    REQUIRE(result.events.size() >= 2);
    const MergeEvent& first = result.events[0];
    const MergeEvent& second = result.events[1];
    INFO("first: t = " << first.time << " heap " << first.heap << " of " << first.n_before << " "
                       << to_string(first.side) << "; second: t = " << second.time << " heap " << second.heap
                       << " of " << second.n_before << " " << to_string(second.side));
    require_relative(second.time, first.time, 1e-12);
    REQUIRE(first.n_before == 4);
    REQUIRE(first.heap == 0);
    REQUIRE(first.side == Side::left);
    REQUIRE(first.kind == EventKind::merge);
    REQUIRE(second.n_before == 3);
    REQUIRE(second.heap == 0);
    REQUIRE(second.side == Side::right);
    REQUIRE(second.kind == EventKind::merge);
    if (result.events.size() > 2) REQUIRE(result.events[2].time > first.time * (1.0 + 1e-12));
    require_relative(result.final_state.total_length(), initial.total_length(), length_conservation);
  }
}

TEST_CASE("a heap with both slopes 1e-9 of the rest disappears first", "[coarsen1d][edge]") {
  constexpr double tiny = 1e-10;
  // Heap 1 (l > r) moves right and heap 3 (l < r) moves left, towards the tiny heap 2.
  const Landscape initial = landscape_of({0.10, 0.16, tiny, 0.11, 0.13}, {0.14, 0.09, tiny, 0.15, 0.12});
  for (Boundary boundary : {Boundary::periodic, Boundary::walls}) {
    for (IntegratorKind integrator : all_integrators()) DYNAMIC_SECTION(case_name(boundary, integrator)) {
      const RunResult result = simulate(initial, params_for(boundary), options_for(integrator, 1e-8));
      REQUIRE(!result.events.empty());
      const MergeEvent& first = result.events.front();
      INFO("first event at t = " << first.time);
      REQUIRE(first.n_before == 5);
      REQUIRE(first.heap == 2);
      REQUIRE(first.kind == EventKind::merge);
      // The other heaps' slopes change at rates of order C / 0.1, so nothing else can happen in 1e-6.
      REQUIRE(first.time < 1e-6);
      if (result.events.size() > 1) REQUIRE(result.events[1].time > 1e-6);
      require_relative(result.final_state.total_length(), initial.total_length(), length_conservation);
      if (boundary == Boundary::periodic) REQUIRE(result.final_state.size() == 1);
    }
  }
}

TEST_CASE("normal distribution sigma = 0.01 coarsens to one heap", "[coarsen1d][edge]") {
  const InitialStateSpec spec{100, InitialDistribution::normal, 0.01, 1.0};
  const Landscape initial = realisation_landscape(spec, Boundary::periodic, 11, 0);
  const RunResult result = simulate(initial, params_for(Boundary::periodic), RunOptions{});
  require_full_coarsening(initial, result);
}

TEST_CASE("uniform N0 = 10000 single run coarsens to one heap", "[coarsen1d][edge]") {
  const InitialStateSpec spec{10000, InitialDistribution::uniform, 0.2, 1.0};
  const Landscape initial = realisation_landscape(spec, Boundary::periodic, 5, 0);
  const RunResult result = simulate(initial, params_for(Boundary::periodic), RunOptions{});
  require_full_coarsening(initial, result);
}

TEST_CASE("uniform N0 = 500 coarsens to one heap with every integrator", "[coarsen1d][edge]") {
  const InitialStateSpec spec{500, InitialDistribution::uniform, 0.2, 1.0};
  const Landscape initial = realisation_landscape(spec, Boundary::periodic, 3, 0);
  for (IntegratorKind integrator : all_integrators()) DYNAMIC_SECTION(to_string(integrator)) {
    const RunResult result = simulate(initial, params_for(Boundary::periodic), options_for(integrator, 1e-8));
    require_full_coarsening(initial, result);
  }
}

TEST_CASE("t_end far beyond the last event: same events, t_final = t_end", "[coarsen1d][edge]") {
  const Landscape initial =
      landscape_of({0.07, 0.12, 0.05, 0.11, 0.06, 0.09}, {0.1, 0.04, 0.13, 0.08, 0.06, 0.09});
  for (Boundary boundary : {Boundary::periodic, Boundary::walls}) {
    for (IntegratorKind integrator : all_integrators()) DYNAMIC_SECTION(case_name(boundary, integrator)) {
      const RunResult free_run = simulate(initial, params_for(boundary), options_for(integrator, 1e-8));
      RunOptions options = options_for(integrator, 1e-8);
      options.t_end = 1e6;
      const RunResult bounded = simulate(initial, params_for(boundary), options);
      REQUIRE(!free_run.events.empty());
      REQUIRE(free_run.t_final == free_run.events.back().time);
      REQUIRE(bounded.t_final == 1e6);
      REQUIRE(bounded.events.size() == free_run.events.size());
      for (std::size_t k = 0; k < free_run.events.size(); ++k) {
        const MergeEvent& e = bounded.events[k];
        const MergeEvent& f = free_run.events[k];
        REQUIRE(e.n_before == f.n_before);
        REQUIRE(e.heap == f.heap);
        REQUIRE(e.side == f.side);
        REQUIRE(e.kind == f.kind);
        require_relative(e.time, f.time, 1e-12);
      }
      REQUIRE(bounded.final_state.size() == free_run.final_state.size());
      for (std::size_t i = 0; i < free_run.final_state.size(); ++i) {
        for (const auto& [got, expected] : {std::pair{bounded.final_state.l[i], free_run.final_state.l[i]},
                                            std::pair{bounded.final_state.r[i], free_run.final_state.r[i]}}) {
          REQUIRE(std::abs(got - expected) <= 1e-12 * free_run.final_state.total_length());
        }
      }
    }
  }
}

TEST_CASE("the merge bracket takes an upper end on zero, and a function that changes between calls", "[coarsen1d][edge]") {
  gsl_function on_zero{[](double x, void*) { return 1.0 - x; }, nullptr};
  CHECK(nvs::coarsen1d::bracket_root_from_above(on_zero, 0.0, 1.0, 1e-12) == 1.0);
  // Positive at lo when first asked, then not: Brent's set-up sees no change of sign.
  int calls = 0;
  gsl_function changing{[](double x, void* counter) {
                          const int call = ++*static_cast<int*>(counter);
                          return x < 0.5 ? (call == 1 ? 1.0 : -1.0) : -1.0;
                        },
                        &calls};
  const double at = nvs::coarsen1d::bracket_root_from_above(changing, 0.0, 1.0, 1e-12);
  CHECK(at == 1.0);
}

TEST_CASE("a slope of 1e-30 among slopes of 0.1 merges first in a bounded number of steps", "[coarsen1d][edge]") {
  const Landscape initial = landscape_of({0.11, 0.08, 0.10, 1e-30, 0.09, 0.07}, {0.09, 0.12, 0.10, 0.09, 0.11, 0.09});
  // Six heaps with slopes of order 0.1 need a few hundred steps; the hang took over 1e7.
  constexpr long step_bound = 100000;
  for (IntegratorKind integrator : all_integrators()) DYNAMIC_SECTION(to_string(integrator)) {
    RunOptions options = options_for(integrator, 1e-8);
    options.t_end = 5.0;
    const RunResult result = simulate(initial, params_for(Boundary::walls), options);
    INFO("steps " << result.stats.steps);
    REQUIRE(result.stats.steps < step_bound);
    REQUIRE(!result.events.empty());
    REQUIRE(result.events.front().heap == 3);
    REQUIRE(result.events.front().side == Side::left);
    REQUIRE(result.events.front().time < 1e-6);
    require_relative(result.final_state.total_length(), initial.total_length(), length_conservation);
  }
  RunOptions below_floor = options_for(IntegratorKind::dopri5, 1e-8);
  below_floor.atol = 1e-45;
  REQUIRE_THROWS_WITH(simulate(initial, params_for(Boundary::walls), below_floor),
                      Catch::Contains("1e-45") && Catch::Contains("round-off floor"));
}
