// The slope-form simulation (eq. 4.4-4.5, nvs::coarsen1d::simulate) against the independent peak-form
// reference (eq. 4.1-4.3, reference/xz_reference.hpp) on N = 2..8 heaps from fixed random slopes and
// on near-degenerate landscapes with one slope 1e-6 of the others, on the ring (dimensionless) and
// between walls (the experiment's C and L):
// (1) every integrator at rtol 1e-10 gives the reference's events exactly (n_before, heap, side,
//     kind); merge times agree within 1e-8 relative for ARKODE ERK, GSL rk8pd and nvs-dopri5 at
//     rtol 1e-10, and for CVODE BDF and Adams at rtol 1e-12 (measured at 1e-10 before the default
//     absolute tolerance was tied to the shortest slope: BDF off by up to 2e-7 and Adams by up to
//     5e-8 on the slopes 1e-6 of the others, and BDF by 1.5e-8 on a long run between walls);
// (2) the state part-way through a run (t_end between two merges): slope lengths and the peak
//     positions and heights of the trajectory snapshot within 1e-8 of L;
// (3) the periodic ring conserves the total length sum(l) + sum(r) to 1e-12 relative, with each
//     integrator at the rtol of (1).
// Symmetric states (all slopes equal) are left out: the slope form keeps them exactly, the peak form
// forms l - r inexactly and lets them merge.
#include "coarsen1d/simulate.hpp"
#include "reference/xz_reference.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace nvs::coarsen1d;
using nvs::reference::integrate_peak_form;
using nvs::reference::XzResult;

constexpr double run_rtol = 1e-10;
constexpr double reference_tol = 1e-13;  // reference merge times are good to ~1e-13 relative
constexpr double time_agreement = 1e-8;
constexpr double state_agreement = 1e-8;  // fraction of L
constexpr double length_conservation = 1e-12;
constexpr double inf = std::numeric_limits<double>::infinity();

struct Case {
  std::string name;
  Landscape landscape;
  ModelParams params;
  double length;  // L
};

double total_length(const Landscape& landscape) {
  double total = 0.0;
  for (std::size_t i = 0; i < landscape.size(); ++i) total += landscape.l[i] + landscape.r[i];
  return total;
}

// Ring: dimensionless, C = 1 and L = 1, with sum l = sum r = L/2 each (docs/design.md section 4.6).
// Walls: the experiment of section 4.2, C = 0.2e-3 m^2/s and L = 0.3 m, all lengths rescaled together.
Case make_case(std::string name, std::vector<double> l, std::vector<double> r, Boundary boundary) {
  const bool ring = boundary == Boundary::periodic;
  const double length = ring ? 1.0 : 0.3;
  double sum_l = 0.0, sum_r = 0.0;
  for (std::size_t i = 0; i < l.size(); ++i) {
    sum_l += l[i];
    sum_r += r[i];
  }
  const double scale_l = ring ? 0.5 * length / sum_l : length / (sum_l + sum_r);
  const double scale_r = ring ? 0.5 * length / sum_r : length / (sum_l + sum_r);
  for (auto& v : l) v *= scale_l;
  for (auto& v : r) v *= scale_r;
  Case c{std::move(name) + (ring ? " (ring)" : " (walls)"), {}, {}, length};
  c.landscape.l = std::move(l);
  c.landscape.r = std::move(r);
  c.params.C = ring ? 1.0 : 0.2e-3;
  c.params.boundary = boundary;
  return c;
}

std::vector<Case> cases() {
  std::vector<Case> all;
  std::mt19937_64 rng(20240607);
  // Uniform on (0.05, 1) from the raw 64-bit output, identical on every standard library.
  auto draw = [&rng] { return 0.05 + 0.95 * static_cast<double>(rng() >> 11) * 0x1p-53; };
  for (Boundary boundary : {Boundary::periodic, Boundary::walls}) {
    for (int n = 2; n <= 8; ++n) {
      std::vector<double> l, r;
      for (int i = 0; i < n; ++i) {
        l.push_back(draw());
        r.push_back(draw());
      }
      all.push_back(make_case("random N = " + std::to_string(n), l, r, boundary));
    }
    // r_1 = 1e-6 of the others. Heap 2 has r_2 < l_2, so f(r_2, l_2) < 0 and r_1 first grows ...
    all.push_back(make_case("tiny r_1, growing", {0.2, 0.3, 0.25, 0.15, 0.1}, {0.35, 0.25e-6, 0.2, 0.3, 0.15},
                            boundary));
    // ... while here r_2 > l_2 and r_1 closes at once, at t ~ 1e-6 of the other merge times; l_4
    // is 1e-6 of the others too and closes as well.
    all.push_back(make_case("tiny r_1, closing", {0.2, 0.3, 0.15, 0.3, 0.3e-6, 0.2},
                            {0.35, 0.25e-6, 0.3, 0.1, 0.2, 0.25}, boundary));
  }
  return all;
}

// The rtol at which an integrator meets time_agreement and length_conservation (see the header).
double accurate_rtol(IntegratorKind integrator) {
  const bool cvode = integrator == IntegratorKind::cvode_bdf || integrator == IntegratorKind::cvode_adams;
  return cvode ? 1e-12 : run_rtol;
}

RunResult run_main(const Case& c, IntegratorKind integrator, double rtol, double t_end,
                   std::vector<Snapshot>* snapshots = nullptr) {
  RunOptions options;
  options.integrator = integrator;
  options.rtol = rtol;
  options.t_end = t_end;
  TrajectoryRequest trajectory;
  if (snapshots != nullptr) {
    trajectory.every = t_end;
    trajectory.observer = [snapshots](const Snapshot& s) { snapshots->push_back(s); };
  }
  return simulate(c.landscape, c.params, options, trajectory);
}

std::string describe(double time, int n_before, int heap, const std::string& side, const std::string& kind) {
  std::ostringstream text;
  text << std::setprecision(17) << "t = " << time << ", n_before " << n_before << ", heap " << heap << " " << side
       << " " << kind;
  return text.str();
}

void check_events(const std::vector<MergeEvent>& got, const XzResult& reference, bool check_times) {
  std::string got_list, reference_list;
  for (const auto& e : got) got_list += "\n  " + describe(e.time, e.n_before, e.heap, to_string(e.side), to_string(e.kind));
  for (const auto& e : reference.events) reference_list += "\n  " + describe(e.time, e.n_before, e.heap, e.side, e.kind);
  INFO("simulate:" << got_list << "\nreference:" << reference_list);
  REQUIRE(got.size() == reference.events.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    const auto& a = got[k];
    const auto& b = reference.events[k];
    INFO("event " << k);
    CHECK(a.n_before == b.n_before);
    CHECK(a.heap == b.heap);
    CHECK(to_string(a.side) == b.side);
    CHECK(to_string(a.kind) == b.kind);
    if (check_times) CHECK(std::abs(a.time - b.time) <= time_agreement * b.time);
  }
}

}  // namespace

TEST_CASE("slope-form merges match the peak-form reference", "[coarsen1d][reference]") {
  for (const Case& c : cases()) {
    const XzResult reference = integrate_peak_form(c.landscape, c.params, reference_tol);
    INFO(c.name);
    // The comparison of event order is only meaningful if no two events are near-simultaneous.
    for (std::size_t k = 1; k < reference.events.size(); ++k) {
      REQUIRE(reference.events[k].time - reference.events[k - 1].time > 1e-6 * reference.events[k].time);
    }
    REQUIRE(reference.events.size() >= 1);
    for (IntegratorKind integrator : all_integrators()) {
      INFO("integrator " << to_string(integrator));
      const double rtol = accurate_rtol(integrator);
      if (rtol != run_rtol) {
        INFO("rtol " << run_rtol);
        check_events(run_main(c, integrator, run_rtol, inf).events, reference, false);
      }
      INFO("rtol " << rtol);
      const RunResult run = run_main(c, integrator, rtol, inf);
      check_events(run.events, reference, true);
      REQUIRE(run.final_state.size() == reference.final_state.size());
      CHECK(run.final_state.left_wall_heap == reference.final_state.left_wall_heap);
      CHECK(run.final_state.right_wall_heap == reference.final_state.right_wall_heap);
      for (std::size_t i = 0; i < run.final_state.size(); ++i) {
        CHECK(std::abs(run.final_state.l[i] - reference.final_state.l[i]) <= state_agreement * c.length);
        CHECK(std::abs(run.final_state.r[i] - reference.final_state.r[i]) <= state_agreement * c.length);
      }
    }
  }
}

TEST_CASE("slope-form state part-way through a run matches the peak-form reference", "[coarsen1d][reference]") {
  for (const Case& c : cases()) {
    const XzResult full = integrate_peak_form(c.landscape, c.params, reference_tol);
    if (full.events.size() < 2) continue;
    // Halfway between the middle two events.
    const std::size_t k = full.events.size() / 2;
    const double t_end = 0.5 * (full.events[k - 1].time + full.events[k].time);
    const XzResult reference = integrate_peak_form(c.landscape, c.params, reference_tol, t_end);
    INFO(c.name << ", t_end = " << t_end);
    for (IntegratorKind integrator : all_integrators()) {
      INFO("integrator " << to_string(integrator));
      std::vector<Snapshot> snapshots;
      const RunResult run = run_main(c, integrator, accurate_rtol(integrator), t_end, &snapshots);
      check_events(run.events, reference, true);
      REQUIRE(run.final_state.size() == reference.final_state.size());
      REQUIRE(snapshots.size() == 2);
      const Snapshot& last = snapshots.back();
      CHECK(last.t == t_end);
      CHECK(last.ids == reference.final_ids);
      REQUIRE(last.x.size() == reference.final_x.size());
      for (std::size_t i = 0; i < run.final_state.size(); ++i) {
        INFO("heap " << i);
        CHECK(std::abs(run.final_state.l[i] - reference.final_state.l[i]) <= state_agreement * c.length);
        CHECK(std::abs(run.final_state.r[i] - reference.final_state.r[i]) <= state_agreement * c.length);
        CHECK(std::abs(last.x[i] - reference.final_x[i]) <= state_agreement * c.length);
        CHECK(std::abs(last.z[i] - reference.final_z[i]) <= state_agreement * c.length);
      }
    }
  }
}

TEST_CASE("the periodic ring conserves the total slope length", "[coarsen1d][reference]") {
  for (const Case& c : cases()) {
    if (c.params.boundary != Boundary::periodic) continue;
    const XzResult full = integrate_peak_form(c.landscape, c.params, reference_tol);
    // At the end of the run (one heap left) and part-way, between the first two merges.
    std::vector<double> stops{inf};
    if (full.events.size() >= 2) stops.push_back(0.5 * (full.events[0].time + full.events[1].time));
    for (IntegratorKind integrator : all_integrators()) {
      for (double t_end : stops) {
        INFO(c.name << ", integrator " << to_string(integrator) << ", t_end = " << t_end);
        const RunResult run = run_main(c, integrator, accurate_rtol(integrator), t_end);
        CHECK(std::abs(total_length(run.final_state) - c.length) <= length_conservation * c.length);
      }
    }
  }
}
