// Fitting C of eq. 4.1 from peak trajectories (thesis Fig. 4.7, coarsen1d/fit_c.hpp).
// (1) Exact eq. 4.1 kinematics: a heap between two fixed valleys a and a + w obeys, with
//     u = 2 (x - a)/w - 1, du/dt = 4 C u / (w^2 (1 + u^2)), solved exactly by
//     t = w^2 [ln(u/u0) + (u^2 - u0^2)/2] / (4 C); sampled at uniform t (u by Newton), the fit must
//     return C to the finite-difference error of the local quadratic, which is tiny here; also with
//     x wrapped into [0, L) on the ring, and from x alone (midpoint valleys) for one heap in a box.
// (2) Trajectories of the slope model (nvs::coarsen1d::simulate) with C = 0.37 on 8 heaps, fitted from
//     the l,r columns and from x,z alone (eq. 4.3 valleys), on the ring and between walls; the
//     tolerance is a Richardson estimate of the finite-difference bias plus 5 standard errors.
// (3) Bad input: InputError naming the offending value.
#include "coarsen1d/fit_c.hpp"
#include "coarsen1d/simulate.hpp"
#include "common/csv_table.hpp"
#include "common/error.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace nvs::coarsen1d;

constexpr double exact_C = 0.37;

// A fresh directory under the system temp dir, removed at scope exit.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::random_device device;
    path = std::filesystem::temp_directory_path() / ("nvs-fit-c-" + std::to_string(device()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto file = path / name;
    std::ofstream(file) << text;
    return file;
  }
};

// |u(t)| of the exact single-heap solution above, by Newton on
// g(u) = ln(u/u0) + (u^2 - u0^2)/2 - 4 C t / w^2, with g' = 1/u + u > 0 (u0 > 0).
double exact_u(double t, double u0, double w, double C) {
  constexpr int newton_iterations = 50;
  const double target = 4.0 * C * t / (w * w);
  double u = u0;
  for (int k = 0; k < newton_iterations; ++k) {
    const double g = std::log(u / u0) + 0.5 * (u * u - u0 * u0) - target;
    u -= g / (1.0 / u + u);
  }
  return u;
}

struct Box {
  double a, w, u0;  // valleys at a and a + w; initial u, sign gives the direction of motion
};

// Samples of several independent heaps, each between fixed valleys, as a t,heap,x,l,r table; x is
// shifted by `shift` and wrapped into [0, L) (for the ring) when wrap is set.
std::string exact_table(const std::vector<Box>& boxes, double dt, int frames, double shift, double L, bool wrap,
                        bool slope_columns) {
  nvs::CsvText csv(slope_columns ? std::vector<std::string>{"t", "heap", "x", "l", "r"}
                                 : std::vector<std::string>{"t", "heap", "x"});
  for (int k = 0; k < frames; ++k) {
    const double t = dt * k;
    for (std::size_t h = 0; h < boxes.size(); ++h) {
      const Box& b = boxes[h];
      const double u = std::copysign(exact_u(t, std::abs(b.u0), b.w, exact_C), b.u0);
      const double x = b.a + 0.5 * b.w * (1.0 + u);
      const double x_out = wrap ? std::fmod(x + shift, L) : x + shift;
      csv << t << static_cast<long long>(h) << x_out;
      if (slope_columns) csv << x - b.a << b.a + b.w - x;
      csv.end_row();
    }
  }
  return csv.text();
}

// Initial landscape of 8 heaps with unequal slopes; on the ring the l's and r's are rescaled to L/2
// each so the landscape closes, with walls all lengths together to L (docs/design.md section 4.6).
Landscape eight_heaps(Boundary boundary) {
  Landscape s;
  s.l = {0.9, 1.6, 0.7, 1.3, 1.1, 0.6, 1.5, 1.0};
  s.r = {1.2, 0.8, 1.4, 0.9, 1.7, 1.0, 0.7, 1.3};
  double sum_l = 0.0, sum_r = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    sum_l += s.l[i];
    sum_r += s.r[i];
  }
  const double scale_l = boundary == Boundary::periodic ? 0.5 / sum_l : 1.0 / (sum_l + sum_r);
  const double scale_r = boundary == Boundary::periodic ? 0.5 / sum_r : 1.0 / (sum_l + sum_r);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.l[i] *= scale_l;
    s.r[i] *= scale_r;
  }
  return s;
}

// Runs the slope model with C = 0.37, L = 1 and writes its trajectory with the given columns.
std::filesystem::path simulated_trajectory(const TempDir& dir, Boundary boundary, bool slope_columns, double every,
                                           double t_end) {
  ModelParams params;
  params.C = exact_C;
  params.boundary = boundary;
  RunOptions options;
  options.rtol = 1e-10;
  options.t_end = t_end;
  nvs::CsvText csv(slope_columns ? std::vector<std::string>{"t", "heap", "x", "z", "l", "r"}
                                 : std::vector<std::string>{"t", "heap", "x", "z"});
  TrajectoryRequest request;
  request.every = every;
  request.observer = [&](const Snapshot& s) {
    for (std::size_t i = 0; i < s.ids.size(); ++i) {
      csv << s.t << static_cast<long long>(s.ids[i]) << s.x[i] << s.z[i];
      if (slope_columns) csv << s.l[i] << s.r[i];
      csv.end_row();
    }
  };
  const RunResult run = simulate(eight_heaps(boundary), params, options, request);
  REQUIRE(run.events.size() >= 2);  // the fit must cope with disappearances
  return dir.write(to_string(boundary) + (slope_columns ? "-lr-" : "-z-") + std::to_string(every) + ".csv", csv.text());
}

void require_input_error(const std::function<void()>& action, const std::string& fragment) {
  try {
    action();
    FAIL("no InputError; expected one mentioning '" << fragment << "'");
  } catch (const nvs::InputError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains(fragment));
  }
}

}  // namespace

TEST_CASE("fit-c recovers C from exact eq. 4.1 kinematics", "[coarsen1d][fit-c]") {
  const TempDir dir;
  // Three heaps in adjacent boxes filling [0, 1]; time scales w^2/(4C) ~ 0.03-0.17.
  const std::vector<Box> boxes = {{0.0, 0.3, 0.1}, {0.3, 0.5, -0.05}, {0.8, 0.2, 0.2}};
  constexpr double dt = 1e-4;
  constexpr int frames = 400;
  // Derivative error of the 7-point quadratic: (7/6) h^2 d^3x/dt^3, with h/(time scale) <~ 4e-3 a
  // relative error <~ 2e-5 per sample; it falls as h^2 (1.1e-5 on C at h = 2e-4, 2.7e-6 at 1e-4).
  constexpr double relative_tolerance = 1e-5;
  FitCOptions options;
  options.boundary = Boundary::walls;

  SECTION("l,r columns, walls") {
    const FitCResult fit = fit_c(dir.write("exact.csv", exact_table(boxes, dt, frames, 0.0, 1.0, false, true)), options);
    INFO("C = " << fit.C << " +- " << fit.C_stderr);
    CHECK(fit.valleys == ValleySource::columns);
    CHECK(fit.heaps == 3);
    CHECK(fit.samples == 3 * (frames - 6));  // 3 samples at each end lack a centred window
    CHECK(fit.window == 7);
    CHECK(fit.C == Approx(exact_C).epsilon(relative_tolerance));
    CHECK(fit.r_squared > 1.0 - 1e-8);
  }
  SECTION("x wrapped around the ring is unwrapped per heap") {
    options.boundary = Boundary::periodic;
    // Shift so that heap 1 (x from 0.5375 down to ~0.534) crosses the wrap point at x = 1.
    const FitCResult fit =
        fit_c(dir.write("wrapped.csv", exact_table(boxes, dt, frames, 0.464, 1.0, true, true)), options);
    INFO("C = " << fit.C << " +- " << fit.C_stderr);
    CHECK(fit.samples == 3 * (frames - 6));
    CHECK(fit.C == Approx(exact_C).epsilon(relative_tolerance));
  }
  SECTION("x only: midpoint valleys are exact for one heap between walls") {
    const std::vector<Box> one = {{0.0, 1.0, 0.1}};
    const FitCResult fit = fit_c(dir.write("one.csv", exact_table(one, 4.0 * dt, frames, 0.0, 1.0, false, false)), options);
    INFO("C = " << fit.C << " +- " << fit.C_stderr);
    CHECK(fit.valleys == ValleySource::midpoints);
    CHECK(fit.heaps == 1);
    CHECK(fit.C == Approx(exact_C).epsilon(relative_tolerance));
  }
}

TEST_CASE("fit-c recovers C from trajectories of the slope model", "[coarsen1d][fit-c]") {
  const TempDir dir;
  // Sampling every h = 1e-4 against velocity time scales l^2/C ~ 1e-2 (the runs see 3-4 events by
  // t_end); the integration error (rtol 1e-10) is negligible, so the error of C is the h^2 bias of
  // the quadratic-window derivative, (7/6) h^2 d^3x/dt^3 per sample. It is estimated by Richardson
  // from a second fit at 2 h: bias(h) ~ (C(2h) - C(h))/3. The tolerance is twice that plus 5 standard
  // errors (the stderr reflects only the scatter about the line, far below the bias here), and the
  // bias must itself be small, below 1e-4 C.
  constexpr double every = 1e-4;
  constexpr double t_end = 0.05;
  constexpr double bias_multiple = 2.0;
  constexpr double stderr_multiple = 5.0;
  constexpr double largest_relative_bias = 1e-4;
  constexpr double eq_4_3_agreement = 1e-9;  // eq. 4.3 rebuilds the slope lengths to rounding
  for (const Boundary boundary : {Boundary::periodic, Boundary::walls}) {
    FitCOptions options;
    options.boundary = boundary;
    const FitCResult fit = fit_c(simulated_trajectory(dir, boundary, true, every, t_end), options);
    const FitCResult coarse = fit_c(simulated_trajectory(dir, boundary, true, 2.0 * every, t_end), options);
    const FitCResult from_z = fit_c(simulated_trajectory(dir, boundary, false, every, t_end), options);
    const double bias = std::abs(coarse.C - fit.C) / 3.0;
    const double tolerance = bias_multiple * bias + stderr_multiple * fit.C_stderr;
    INFO(to_string(boundary) << ": C = " << fit.C << " +- " << fit.C_stderr << " (" << fit.samples << " samples of "
                             << fit.heaps << " heaps, R^2 = " << fit.r_squared << "); at 2h C = " << coarse.C
                             << "; from x,z C = " << from_z.C << " +- " << from_z.C_stderr << "; tolerance "
                             << tolerance);
    CHECK(fit.valleys == ValleySource::columns);
    CHECK(from_z.valleys == ValleySource::heights);
    CHECK(fit.heaps >= 7);
    CHECK(fit.skipped_window > 0);  // windows straddling the merges were dropped
    CHECK(bias < largest_relative_bias * exact_C);
    CHECK(std::abs(fit.C - exact_C) < tolerance);
    CHECK(std::abs(from_z.C - exact_C) < tolerance);
    CHECK(from_z.C == Approx(fit.C).epsilon(eq_4_3_agreement));
    CHECK(from_z.samples == fit.samples);
    CHECK(fit.r_squared > 0.999);
  }
}

TEST_CASE("fit-c rejects bad input, naming the value", "[coarsen1d][fit-c]") {
  const TempDir dir;
  const FitCOptions defaults;
  const std::string good = "t,heap,x\n0,0,0.2\n1,0,0.3\n2,0,0.4\n";
  const auto fit = [&](const std::string& text, const FitCOptions& options = FitCOptions{}) {
    return [&, text, options] { fit_c(dir.write("bad.csv", text), options); };
  };
  require_input_error([&] { fit_c(dir.path / "missing.csv", defaults); }, "missing.csv");
  require_input_error(fit("t,id,x\n0,0,0.2\n"), "t,id,x");
  require_input_error(fit("t,heap,x\n0,0,nan\n"), "bad.csv:2");
  require_input_error(fit("t,heap,x\n0,0,0.2\n1,2.5,0.3\n"), "heap = 2.5");
  require_input_error(fit("t,heap,x,l,r\n0,0,0.2,-0.1,0.3\n"), "l = -0.1");
  require_input_error(fit("t,heap,x,l\n0,0,0.2,0.1\n"), "has column l but not r");
  require_input_error(fit("t,heap,x\n0,0,0.2\n0,0,0.3\n"), "bad.csv:3: heap 0 at t = 0 repeats line 2");
  FitCOptions walls;
  walls.boundary = Boundary::walls;
  require_input_error(fit("t,heap,x\n0,0,1.5\n", walls), "x = 1.5");
  FitCOptions negative_length;
  negative_length.length = -2.0;
  require_input_error(fit(good, negative_length), "L = -2");
  FitCOptions flat;
  flat.tan_alpha = 0.0;
  require_input_error(fit(good, flat), "tan alpha = 0");
  require_input_error(fit(good, walls), "only 0 usable samples");
}
