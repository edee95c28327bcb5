// Plate mechanics (issue 4; thesis chapter 6 and its appendix A; docs/design.md section 6), each
// result against an independent value:
// (1) the thesis's numbers: centre coefficients 0.00406 and 0.0737, f_22 = 50 Hz for the 1 mm steel
//     plate of 0.62 m, R = 25.3 / 1.58 (plate 2x2 / 1x1) and 5.82 / 1.45 (membrane);
// (2) the plate series against Timoshenko's single (Levy) series for the centre of a rectangle
//     (Timoshenko & Woinowsky-Krieger, Theory of Plates and Shells, eq. 139), written here;
// (3) the series against the long-strip limits (cylindrical bending 5 p b^4 / (384 D); string p b^2 / (8 T));
// (4) the series against a finite-difference solve of the plate equation (tests/reference/plate_fd_reference),
//     for a plate, a membrane, a stressed plate and a rectangle, at the centre and off it;
// (5) the error bound is honest: 20 random plates and points, the true error (against a 1e-14
//     evaluation) never exceeds the reported bound;
// (6) frequencies: omega^2 of a stressed plate is the sum of its plate and membrane parts, and the
//     in-air frequency satisfies its balance and tends to the incompressible closed form;
// (7) R by direct evaluation equals the square-plate closed forms; the thesis's 10 um mylar claim;
// (8) bad input: non-positive dimensions or moduli, nu outside (-1, 0.5), k or l < 1, membrane without T.
#include "plate_mechanics/bending_ratio.hpp"
#include "plate_mechanics/deflection.hpp"
#include "plate_mechanics/materials.hpp"
#include "plate_mechanics/natural_frequency.hpp"
#include "reference/plate_fd_reference.hpp"

#include "common/error.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

namespace {

using namespace nvs::plate;
constexpr double pi = std::numbers::pi;

double relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Timoshenko's Levy series for the centre of a simply supported a x b plate under uniform p.
double timoshenko_centre(double a, double b, double D, double p) {
  double sum = 0.0;
  for (int m = 1; m <= 20001; m += 2) {  // tail below 1e-18 relative
    const double am = m * pi * b / (2.0 * a);
    const double sign = ((m - 1) / 2) % 2 == 0 ? 1.0 : -1.0;
    sum += sign / std::pow(m, 5) * (1.0 - (am * std::tanh(am) + 2.0) / (2.0 * std::cosh(am)));
  }
  return 4.0 * p * std::pow(a, 4) / (std::pow(pi, 5) * D) * sum;
}

Plate thesis_steel_plate() {
  const Material steel = *find_material("steel");
  return {0.62, 0.62, 1e-3, steel.E, steel.nu, steel.rho, 0.0, PlateKind::plate};
}

Plate mylar_membrane(double T) {
  const Material mylar = *find_material("mylar");
  return {0.62, 0.62, 10e-6, mylar.E, mylar.nu, mylar.rho, T, PlateKind::membrane};
}

}  // namespace

TEST_CASE("plate: the thesis's coefficients, frequency and ratios", "[plate]") {
  const SeriesDeflection plate = centre_coefficient(PlateKind::plate, 1.0, 1e-13);
  const SeriesDeflection membrane = centre_coefficient(PlateKind::membrane, 1.0, 1e-13);
  CHECK(plate.converged);
  CHECK(membrane.converged);
  CHECK(std::abs(plate.w - 0.00406) < 0.000005);    // eq. 6.21, printed to 3 digits
  CHECK(std::abs(membrane.w - 0.0737) < 0.00005);   // eq. 6.22
  CHECK(relative(plate.w, timoshenko_centre(1.0, 1.0, 1.0, 1.0)) < 1e-12);

  const Plate steel = thesis_steel_plate();
  CHECK(std::abs(natural_angular_frequency(steel, 2, 2) / (2.0 * pi) - 50.0) < 0.5);

  CHECK(std::abs(bending_ratio(steel, 2, 2, std::nullopt, 1e-12).R - 25.3) < 0.05);
  CHECK(std::abs(bending_ratio(steel, 1, 1, std::nullopt, 1e-12).R - 1.58) < 0.005);
  const Plate drum = mylar_membrane(50.0);
  CHECK(std::abs(bending_ratio(drum, 2, 2, std::nullopt, 1e-12).R - 5.82) < 0.005);
  CHECK(std::abs(bending_ratio(drum, 1, 1, std::nullopt, 1e-12).R - 1.45) < 0.005);
}

TEST_CASE("plate: series against Timoshenko's single series on rectangles", "[plate]") {
  for (double aspect : {0.5, 1.0, 1.5, 2.0, 3.0}) {
    const SeriesDeflection c = centre_coefficient(PlateKind::plate, aspect, 1e-12);
    INFO("b/a = " << aspect);
    CHECK(relative(c.w, timoshenko_centre(1.0, aspect, 1.0, 1.0)) < 1e-11);
  }
}

TEST_CASE("plate: long strips tend to cylindrical bending and the loaded string", "[plate]") {
  // A strip b = 20 a differs from the infinite strip by ~exp(-pi b / (2 a)) ~ 1e-14 at its centre.
  const StaticLoadCase plate{1.0, 20.0, 1.0, 0.0, 1.0}, membrane{1.0, 20.0, 0.0, 1.0, 1.0};
  CHECK(relative(series_deflection(plate, 0.5, 10.0, 1e-12).w, 5.0 / 384.0) < 1e-10);
  CHECK(relative(series_deflection(membrane, 0.5, 10.0, 1e-12).w, 1.0 / 8.0) < 1e-10);
  CHECK(relative(series_deflection(membrane, 0.2, 10.0, 1e-12).w, 0.5 * 0.2 * 0.8) < 1e-10);
}

TEST_CASE("plate: series against a finite-difference solve", "[plate][fd]") {
  struct Case {
    const char* name;
    StaticLoadCase load;
    double x, y;
  };
  const Case cases[] = {
      {"plate centre", {1.0, 1.0, 1.0, 0.0, 1.0}, 0.5, 0.5},
      {"plate off centre", {1.0, 1.0, 1.0, 0.0, 1.0}, 0.3, 0.71},
      {"membrane off centre", {1.0, 1.0, 0.0, 1.0, 1.0}, 0.3, 0.71},
      {"stressed plate", {1.0, 1.0, 1.0, 10.0, 1.0}, 0.5, 0.5},
      {"rectangle 2 x 1", {2.0, 1.0, 1.0, 0.0, 1.0}, 1.3, 0.4},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    const SeriesDeflection series = series_deflection(c.load, c.x, c.y, 1e-12);
    const auto fd = nvs::reference::fd_plate_deflection(c.load.a, c.load.b, c.load.D, c.load.T, c.load.p, c.x, c.y, 101);
    // Richardson-extrapolated 5-point FD: its own estimate bounds its error (measured 1e-9 relative).
    CHECK(std::abs(series.w - fd.w) <= fd.error_estimate);
    CHECK(relative(series.w, fd.w) < 1e-6);
  }
}

TEST_CASE("plate: the error bound is never below the true error", "[plate]") {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> side(0.2, 2.0), unit(0.01, 0.99), log_tension(-2.0, 3.0);
  int plates = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int kind = trial % 3;  // plate, membrane, stressed plate
    const StaticLoadCase load{side(rng), side(rng), kind == 1 ? 0.0 : 1.0, kind == 0 ? 0.0 : std::pow(10.0, log_tension(rng)),
                              1.0};
    const double x = unit(rng) * load.a, y = unit(rng) * load.b;
    const SeriesDeflection exact = series_deflection(load, x, y, 1e-14);
    for (double tol : {1e-3, 1e-6, 1e-9}) {
      const SeriesDeflection d = series_deflection(load, x, y, tol);
      INFO("trial " << trial << " tol " << tol << " a " << load.a << " b " << load.b << " T " << load.T << " at " << x << ", " << y);
      CHECK(d.converged);
      CHECK(std::abs(d.w - exact.w) <= d.error_estimate + exact.error_estimate);
      CHECK(d.error_estimate <= tol * std::abs(d.w));
    }
    ++plates;
  }
  CHECK(plates == 20);
}

TEST_CASE("plate: frequencies of plates, membranes and stressed plates", "[plate]") {
  const Plate steel = thesis_steel_plate();
  Plate rectangle = steel;
  rectangle.b = 0.4;
  rectangle.T = 300.0;
  Plate bending_only = rectangle, tension_only = rectangle;
  bending_only.T = 0.0;
  tension_only.kind = PlateKind::membrane;
  for (auto [k, l] : {std::pair{1, 1}, std::pair{1, 2}, std::pair{3, 2}}) {
    const double w2 = std::pow(natural_angular_frequency(rectangle, k, l), 2);
    const double wb2 = std::pow(natural_angular_frequency(bending_only, k, l), 2);
    const double wt2 = std::pow(natural_angular_frequency(tension_only, k, l), 2);
    CHECK(relative(w2, wb2 + wt2) < 1e-14);
    // Membrane: wave speed sqrt(T / rho h) times the wavenumber of sin(k pi x/a) sin(l pi y/b).
    const double K = pi * std::sqrt(k * k / (0.62 * 0.62) + l * l / (0.4 * 0.4));
    CHECK(relative(std::sqrt(wt2), K * std::sqrt(300.0 / mass_per_area(rectangle))) < 1e-14);
  }
}

TEST_CASE("plate: in-air frequency is self-consistent and has the incompressible limit", "[plate]") {
  const Plate drum = mylar_membrane(50.0);
  AirLoading air;
  const AirFrequency f = natural_angular_frequency_in_air(drum, 2, 2, air);
  const double K2 = mode_wavenumber_squared(drum, 2, 2);
  const double rho_add = air.rho_air / std::sqrt(K2 - f.omega * f.omega * air.rho_air / air.bulk_modulus);
  CHECK(relative(f.omega * f.omega * (mass_per_area(drum) + rho_add), 50.0 * K2) < 1e-12);
  CHECK(relative(f.added_mass, rho_add) < 1e-12);
  air.bulk_modulus = 1e30;  // incompressible: rho_add = rho_air / K, omega^2 = T K^2 / (rho h + rho_add)
  const AirFrequency stiff = natural_angular_frequency_in_air(drum, 2, 2, air);
  CHECK(relative(stiff.omega, std::sqrt(50.0 * K2 / (mass_per_area(drum) + 1.2 / std::sqrt(K2)))) < 1e-12);
}

TEST_CASE("plate: R by direct evaluation; the 10 um mylar membrane in air", "[plate]") {
  const Plate steel = thesis_steel_plate();
  const double c_plate = centre_coefficient(PlateKind::plate, 1.0, 1e-13).w;
  const double c_membrane = centre_coefficient(PlateKind::membrane, 1.0, 1e-13).w;
  for (auto [k, l] : {std::pair{1, 1}, std::pair{2, 2}, std::pair{1, 3}}) {
    const double s = k * k + l * l;
    CHECK(relative(bending_ratio(steel, k, l, std::nullopt, 1e-12).R, c_plate * s * s * std::pow(pi, 4)) < 1e-10);
    CHECK(relative(bending_ratio(mylar_membrane(20.0), k, l, std::nullopt, 1e-12).R, c_membrane * s * pi * pi) < 1e-10);
  }
  // Thesis footnote: R < 1 for the 2x2 mode of a 0.62 m, 10 um mylar membrane in air. It holds with
  // the mode's wavenumber pi sqrt(k^2 + l^2) / L, for any tension well below acoustic coincidence,
  // and fails with the thesis's 2 pi sqrt(k^2 + l^2) / L (docs/plate_chladni.md).
  AirLoading air;
  for (double T : {1.0, 10.0, 100.0}) {
    INFO("T = " << T);
    CHECK(bending_ratio(mylar_membrane(T), 2, 2, air, 1e-12).R < 1.0);
  }
  air.wavenumber = AirWavenumber::thesis;
  CHECK(bending_ratio(mylar_membrane(10.0), 2, 2, air, 1e-12).R > 1.0);
}

TEST_CASE("plate: bad input is refused with the value named", "[plate][input]") {
  const Plate good = thesis_steel_plate();
  auto refused = [](Plate p, const std::string& name) {
    INFO(name);
    try {
      validate_plate(p, "test");
      FAIL("accepted");
    } catch (const nvs::InputError& e) {
      CHECK(std::string(e.what()).find(name) != std::string::npos);
    }
  };
  Plate p = good;
  p.a = 0.0;
  refused(p, "a = 0");
  p = good;
  p.h = -1e-3;
  refused(p, "h = -0.001");
  p = good;
  p.E = 0.0;
  refused(p, "E = 0");
  p = good;
  p.rho = -1.0;
  refused(p, "rho = -1");
  p = good;
  p.nu = 0.5;
  refused(p, "nu = 0.5");
  p = good;
  p.nu = -1.0;
  refused(p, "nu = -1");
  p = good;
  p.kind = PlateKind::membrane;
  refused(p, "T = 0");
  CHECK_THROWS_AS(natural_angular_frequency(good, 0, 1), nvs::InputError);
  CHECK_THROWS_AS(natural_angular_frequency(good, 1, 0), nvs::InputError);
  CHECK_THROWS_AS(centre_coefficient(PlateKind::plate, 0.0, 1e-6), nvs::InputError);
  const StaticLoadCase load{1.0, 1.0, 1.0, 0.0, 1.0};
  CHECK_THROWS_AS(series_deflection(load, 1.5, 0.5, 1e-6), nvs::InputError);
  CHECK_THROWS_AS(series_deflection(load, 0.5, 0.5, 0.0), nvs::InputError);
}
