// Tests of the shared module common/ (nvs::common), each against an independent value:
// - random_streams: (seed, k) reproduces its sequence, other k or seed give other sequences;
//   uniform_open01 stays in (0, 1) with mean 1/2, variance 1/12 and P(u < 1/4) = 1/4, and
//   standard_normal has mean 0, variance 1, fourth moment 3 and P(|z| < 1) = erf(1/sqrt 2), all over
//   1e6 draws within 5 standard errors; streams k and k + 1 are uncorrelated within 5 standard errors.
// - statistics: summarize on a hand-computed sample; the KS distance to Exp(1) of three points by
//   hand, of an Exp(1) sample (n = 1e4, below the 1 % critical value 1.63/sqrt n) and of a U(0, 2)
//   sample (near its population value 1/2 - ln(2)/2); quantile_of_sorted by hand; bootstrap_interval
//   of the mean of an Exp(1) sample covers 1 with width 2 * 1.96 / sqrt n within 20 %, resamples
//   indices uniformly, is deterministic per seed and does not count non-finite resamples.
// - power_law_fit: y = 2 x^-3 recovered to 1e-12; coverage of the 95 % interval on synthetic data
//   with log-normal noise of known relative sigma is 95 % +- 3 % and matches the coverage the
//   documented rule (t quantile, covariance scaled by max(1, chi2/dof)) implies; bad input throws
//   nvs::InputError.
// - csv_table: good files; wrong header, bad value, missing field, extra or unknown columns give
//   InputError naming file:line (and column, expected header); CsvText round-trips doubles bit for bit.
// - number_format: format_double round-trips random bit patterns exactly through std::from_chars.
// - atomic_file: content written, no temporary left, failures leave existing files unchanged;
//   JSON written and parsed back; ensure_directory creates nested directories.
// - thread_pool: every index visited exactly once for threads 1, 2, 7 and count 0, 1, 1000; the
//   task's exception (type and message) is rethrown; resolve_thread_count.
// - figures: figure_scripts_dir honours NVS_FIGURE_SCRIPTS; render_figures returns false for a
//   missing or failing script and true exactly when a script really ran.
#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/error.hpp"
#include "common/figures.hpp"
#include "common/number_format.hpp"
#include "common/power_law_fit.hpp"
#include "common/random_streams.hpp"
#include "common/statistics.hpp"
#include "common/thread_pool.hpp"

#include <catch2/catch.hpp>
#include <gsl/gsl_cdf.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;

// A fresh directory under the system temp dir, removed at scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device device;
    path = fs::temp_directory_path() /
           ("nvs-common-" + std::to_string(static_cast<long>(::getpid())) + "-" + std::to_string(device()));
    fs::create_directories(path);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path write(const std::string& name, const std::string& text) const {
    const auto file = path / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> entries_of(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The InputError message of f(), or nothing if f() did not throw InputError.
template <class F>
std::optional<std::string> input_error_of(F&& f) {
  try {
    f();
  } catch (const nvs::InputError& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

struct Moments {
  double mean = 0.0;
  double variance = 0.0;  // population (1/n) variance of the sample; n is large here
};

Moments moments(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  const double n = static_cast<double>(v.size());
  Moments m;
  m.mean = sum / n;
  double squares = 0.0;
  for (double x : v) squares += (x - m.mean) * (x - m.mean);
  m.variance = squares / n;
  return m;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const Moments ma = moments(a), mb = moments(b);
  double cross = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) cross += (a[i] - ma.mean) * (b[i] - mb.mean);
  return cross / static_cast<double>(a.size()) / std::sqrt(ma.variance * mb.variance);
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

constexpr double bound_in_standard_errors = 5.0;

}  // namespace

// ------------------------------------------------------------------------------------ random_streams

TEST_CASE("common: realisation_stream reproduces (seed, k) and separates other k and seeds", "[common]") {
  constexpr int draws = 1000;
  auto sequence = [](std::uint64_t seed, std::uint64_t k) {
    auto stream = nvs::realisation_stream(seed, k);
    std::vector<std::uint64_t> out(draws);
    for (auto& x : out) x = stream();
    return out;
  };
  const auto reference = sequence(42, 7);
  CHECK(sequence(42, 7) == reference);
  // Two independent 64-bit sequences share a value at the same position with probability ~1e-16.
  auto common_positions = [&](const std::vector<std::uint64_t>& other) {
    int same = 0;
    for (int i = 0; i < draws; ++i) same += other[i] == reference[i];
    return same;
  };
  CHECK(common_positions(sequence(42, 8)) == 0);
  CHECK(common_positions(sequence(42, 6)) == 0);
  CHECK(common_positions(sequence(43, 7)) == 0);
  CHECK(common_positions(sequence(7, 42)) == 0);  // seed and k are not interchangeable
  CHECK(common_positions(sequence(42, 7 + (std::uint64_t{1} << 32))) == 0);

  // The derived values reproduce too.
  auto a = nvs::realisation_stream(5, 3), b = nvs::realisation_stream(5, 3);
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    differ += bits(nvs::uniform_open01(a)) != bits(nvs::uniform_open01(b));
    differ += bits(nvs::standard_normal(a)) != bits(nvs::standard_normal(b));
  }
  CHECK(differ == 0);
}

TEST_CASE("common: uniform_open01 lies in (0, 1) with the moments of U(0, 1)", "[common]") {
  constexpr std::size_t n = 1'000'000;
  auto stream = nvs::realisation_stream(2024, 0);
  std::vector<double> u(n);
  double low = 1.0, high = 0.0;
  std::size_t below_quarter = 0;
  for (auto& x : u) {
    x = nvs::uniform_open01(stream);
    low = std::min(low, x);
    high = std::max(high, x);
    below_quarter += x < 0.25;
  }
  CHECK(low > 0.0);
  CHECK(high < 1.0);
  const Moments m = moments(u);
  const double N = static_cast<double>(n);
  // Var u = 1/12; Var (u - 1/2)^2 = 1/80 - 1/144 = 1/180.
  CHECK(std::abs(m.mean - 0.5) < bound_in_standard_errors * std::sqrt(1.0 / 12.0 / N));
  CHECK(std::abs(m.variance - 1.0 / 12.0) < bound_in_standard_errors * std::sqrt(1.0 / 180.0 / N));
  CHECK(std::abs(static_cast<double>(below_quarter) / N - 0.25) <
        bound_in_standard_errors * std::sqrt(0.25 * 0.75 / N));
}

TEST_CASE("common: standard_normal has the moments of N(0, 1)", "[common]") {
  constexpr std::size_t n = 1'000'000;
  auto stream = nvs::realisation_stream(99, 3);
  std::vector<double> z(n);
  double fourth = 0.0;
  std::size_t within_one = 0, not_finite = 0;
  for (auto& x : z) {
    x = nvs::standard_normal(stream);
    not_finite += !std::isfinite(x);
    fourth += x * x * x * x;
    within_one += std::abs(x) < 1.0;
  }
  CHECK(not_finite == 0);
  const double N = static_cast<double>(n);
  const Moments m = moments(z);
  // Var z = 1, Var z^2 = 2, Var z^4 = E z^8 - 9 = 105 - 9 = 96.
  CHECK(std::abs(m.mean) < bound_in_standard_errors * std::sqrt(1.0 / N));
  CHECK(std::abs(m.variance - 1.0) < bound_in_standard_errors * std::sqrt(2.0 / N));
  CHECK(std::abs(fourth / N - 3.0) < bound_in_standard_errors * std::sqrt(96.0 / N));
  const double p_within_one = std::erf(1.0 / std::sqrt(2.0));
  CHECK(std::abs(static_cast<double>(within_one) / N - p_within_one) <
        bound_in_standard_errors * std::sqrt(p_within_one * (1.0 - p_within_one) / N));
}

TEST_CASE("common: neighbouring realisation streams are uncorrelated", "[common]") {
  constexpr std::size_t n = 200'000;
  const double bound = bound_in_standard_errors / std::sqrt(static_cast<double>(n));  // SE of r is 1/sqrt n
  for (std::uint64_t k : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{1000}, std::uint64_t{123456789}}) {
    auto s0 = nvs::realisation_stream(17, k), s1 = nvs::realisation_stream(17, k + 1);
    std::vector<double> u0(n), u1(n);
    for (std::size_t i = 0; i < n; ++i) {
      u0[i] = nvs::uniform_open01(s0);
      u1[i] = nvs::uniform_open01(s1);
    }
    INFO("k = " << k);
    CHECK(std::abs(correlation(u0, u1)) < bound);
    // Also one step out of phase, and through the normal transform.
    std::vector<double> lag0(u0.begin() + 1, u0.end()), lag1(u1.begin(), u1.end() - 1);
    CHECK(std::abs(correlation(lag0, lag1)) < bound);
    auto n0 = nvs::realisation_stream(17, k), n1 = nvs::realisation_stream(17, k + 1);
    for (std::size_t i = 0; i < n; ++i) {
      u0[i] = nvs::standard_normal(n0);
      u1[i] = nvs::standard_normal(n1);
    }
    CHECK(std::abs(correlation(u0, u1)) < bound);
  }
}

// ---------------------------------------------------------------------------------------- statistics

TEST_CASE("common: summarize gives the hand-computed mean and standard error", "[common]") {
  // Sum 40, mean 5; squared deviations 9+1+1+1+0+0+4+16 = 32; s^2 = 32/7; stderr = sqrt(32/7/8) = sqrt(4/7).
  const std::vector<double> sample{2, 4, 4, 4, 5, 5, 7, 9};
  const auto s = nvs::summarize(sample);
  CHECK(s.count == 8);
  CHECK(s.mean == 5.0);
  CHECK(s.stderr_of_mean == Approx(std::sqrt(4.0 / 7.0)).epsilon(1e-14));

  const std::vector<double> single{3.5};
  const auto one = nvs::summarize(single);
  CHECK(one.count == 1);
  CHECK(one.mean == 3.5);
  CHECK(one.stderr_of_mean == 0.0);

  const auto none = nvs::summarize(std::vector<double>{});
  CHECK(none.count == 0);
  CHECK(none.mean == 0.0);
  CHECK(none.stderr_of_mean == 0.0);

  // Two points 1, 3: mean 2, s^2 = 2, stderr = sqrt(2/2) = 1.
  const auto two = nvs::summarize(std::vector<double>{1.0, 3.0});
  CHECK(two.mean == 2.0);
  CHECK(two.stderr_of_mean == Approx(1.0).epsilon(1e-15));
}

TEST_CASE("common: ks_distance_to_unit_exponential on hand-computed small samples", "[common]") {
  // F(x) = 1 - exp(-x). Points 0.2, 0.4, 3 (given unsorted): F = 0.1813, 0.3297, 0.9502 against steps
  // 0, 1/3, 2/3, 1; the largest gap is 2/3 - F(0.4) = exp(-0.4) - 1/3 = 0.33699.
  CHECK(nvs::ks_distance_to_unit_exponential({3.0, 0.2, 0.4}) == Approx(std::exp(-0.4) - 1.0 / 3.0).epsilon(1e-14));
  // Points 0.5, 1, 2: the largest gap is F(0.5) - 0 = 1 - exp(-0.5).
  CHECK(nvs::ks_distance_to_unit_exponential({1.0, 2.0, 0.5}) == Approx(1.0 - std::exp(-0.5)).epsilon(1e-14));
  // Points 0.1, 0.2, 0.3: the largest gap is 1 - F(0.3) = exp(-0.3).
  CHECK(nvs::ks_distance_to_unit_exponential({0.1, 0.2, 0.3}) == Approx(std::exp(-0.3)).epsilon(1e-14));
  // One point at 1: max(F(1), 1 - F(1)) = 1 - exp(-1).
  CHECK(nvs::ks_distance_to_unit_exponential({1.0}) == Approx(1.0 - std::exp(-1.0)).epsilon(1e-14));
  // Values at or below 0 have F = 0: points -1, 0, 5 give max(2/3 - 0, 1 - F(5)) = 2/3.
  CHECK(nvs::ks_distance_to_unit_exponential({-1.0, 0.0, 5.0}) == Approx(2.0 / 3.0).epsilon(1e-14));
}

TEST_CASE("common: ks_distance_to_unit_exponential accepts Exp(1) and rejects U(0, 2)", "[common]") {
  constexpr std::size_t n = 10'000;
  const double critical_1_percent = 1.63 / std::sqrt(static_cast<double>(n));
  auto stream = nvs::realisation_stream(7, 0);
  std::vector<double> exponential(n), uniform(n);
  for (auto& x : exponential) x = -std::log(nvs::uniform_open01(stream));
  for (auto& x : uniform) x = 2.0 * nvs::uniform_open01(stream);
  const double d_exp = nvs::ks_distance_to_unit_exponential(exponential);
  CHECK(d_exp < critical_1_percent);
  CHECK(d_exp > 0.0);
  // U(0, 2) has mean 1 like Exp(1); sup |x/2 - (1 - e^-x)| is at x = ln 2: 1/2 - ln(2)/2 = 0.1534.
  const double d_uniform = nvs::ks_distance_to_unit_exponential(uniform);
  const double population = 0.5 - 0.5 * std::log(2.0);
  CHECK(d_uniform > 5.0 * critical_1_percent);
  CHECK(std::abs(d_uniform - population) < critical_1_percent);
}

TEST_CASE("common: quantile_of_sorted interpolates between order statistics", "[common]") {
  const std::vector<double> sorted{1.0, 2.0, 4.0, 8.0};  // positions p * 3
  CHECK(nvs::quantile_of_sorted(sorted, 0.0) == 1.0);
  CHECK(nvs::quantile_of_sorted(sorted, 1.0) == 8.0);
  CHECK(nvs::quantile_of_sorted(sorted, 0.5) == Approx(3.0).epsilon(1e-15));    // halfway 2..4
  CHECK(nvs::quantile_of_sorted(sorted, 0.25) == Approx(1.75).epsilon(1e-15));  // 1 + 0.75 * 1
  CHECK(nvs::quantile_of_sorted(sorted, 0.9) == Approx(6.8).epsilon(1e-14));    // 4 + 0.7 * 4
  CHECK(nvs::quantile_of_sorted(std::vector<double>{5.0}, 0.3) == 5.0);
  CHECK_THROWS_AS(nvs::quantile_of_sorted(std::vector<double>{}, 0.5), std::invalid_argument);
}

TEST_CASE("common: bootstrap_interval of an exponential mean", "[common]") {
  constexpr std::size_t n = 1000;
  constexpr std::size_t resamples = 2000;
  auto stream = nvs::realisation_stream(31, 0);
  std::vector<double> sample(n);
  for (auto& x : sample) x = -std::log(nvs::uniform_open01(stream));  // Exp(1): mean 1, sigma 1
  auto mean_of = [&](std::span<const std::size_t> indices) {
    double sum = 0.0;
    for (std::size_t i : indices) sum += sample.at(i);
    return sum / static_cast<double>(indices.size());
  };
  const auto interval = nvs::bootstrap_interval(n, resamples, 0.95, 11, mean_of);
  CHECK(interval.resamples == resamples);
  CHECK(interval.lo < 1.0);
  CHECK(interval.hi > 1.0);
  const double sample_mean = nvs::summarize(sample).mean;
  CHECK(interval.lo < sample_mean);
  CHECK(interval.hi > sample_mean);
  const double expected_width = 2.0 * 1.96 * 1.0 / std::sqrt(static_cast<double>(n));
  CHECK(std::abs((interval.hi - interval.lo) / expected_width - 1.0) < 0.2);

  const auto again = nvs::bootstrap_interval(n, resamples, 0.95, 11, mean_of);
  CHECK(bits(again.lo) == bits(interval.lo));
  CHECK(bits(again.hi) == bits(interval.hi));
  const auto other_seed = nvs::bootstrap_interval(n, resamples, 0.95, 12, mean_of);
  CHECK((other_seed.lo != interval.lo || other_seed.hi != interval.hi));
}

TEST_CASE("common: bootstrap_interval draws uniform indices and skips non-finite resamples", "[common]") {
  constexpr std::size_t count = 10;
  constexpr std::size_t resamples = 10'000;
  std::vector<std::size_t> hits(count, 0);
  std::size_t calls = 0, finite = 0, wrong_size = 0, out_of_range = 0;
  auto statistic = [&](std::span<const std::size_t> indices) {
    ++calls;
    wrong_size += indices.size() != count;
    for (std::size_t i : indices) {
      if (i < count) ++hits[i];
      else ++out_of_range;
    }
    if (indices[0] % 2 == 0) return std::numeric_limits<double>::quiet_NaN();
    ++finite;
    return static_cast<double>(indices[0]);  // an odd index: 1, 3, 5, 7 or 9
  };
  const auto interval = nvs::bootstrap_interval(count, resamples, 0.9, 5, statistic);
  CHECK(calls == resamples);
  CHECK(wrong_size == 0);
  CHECK(out_of_range == 0);
  CHECK(interval.resamples == finite);
  CHECK(std::abs(static_cast<double>(finite) / static_cast<double>(resamples) - 0.5) <
        bound_in_standard_errors * std::sqrt(0.25 / static_cast<double>(resamples)));
  // Among the finite values (odd indices, equally likely) the 5 % and 95 % quantiles are 1 and 9.
  CHECK(interval.lo == 1.0);
  CHECK(interval.hi == 9.0);
  const double draws = static_cast<double>(count * resamples);
  for (std::size_t i = 0; i < count; ++i) {
    INFO("index " << i);
    CHECK(std::abs(static_cast<double>(hits[i]) / draws - 0.1) <
          bound_in_standard_errors * std::sqrt(0.1 * 0.9 / draws));
  }
  const auto empty = nvs::bootstrap_interval(0, 100, 0.95, 1, statistic);
  CHECK(empty.resamples == 0);
  const auto never_finite =
      nvs::bootstrap_interval(5, 100, 0.95, 1, [](std::span<const std::size_t>) { return std::numeric_limits<double>::infinity(); });
  CHECK(never_finite.resamples == 0);
}

// ------------------------------------------------------------------------------------- power_law_fit

TEST_CASE("common: fit_power_law recovers an exact power law", "[common]") {
  const std::vector<double> x{1.0, 2.0, 3.0, 5.0, 8.0, 13.0, 21.0};
  std::vector<double> y, sigma;
  for (double xi : x) {
    y.push_back(2.0 * std::pow(xi, -3.0));
    sigma.push_back(0.01 * y.back());
  }
  const auto fit = nvs::fit_power_law(x, y, sigma, 0.95);
  CHECK(std::abs(fit.exponent + 3.0) < 1e-12);
  CHECK(std::abs(fit.prefactor / 2.0 - 1.0) < 1e-12);
  CHECK(fit.points == 7);
  CHECK(fit.chi2_per_dof < 1e-20);
  CHECK(fit.exponent_ci_lo < -3.0);
  CHECK(fit.exponent_ci_hi > -3.0);
  // chi2 < dof, so the interval is t_{0.975, 5} * sqrt(cov11) with the unscaled covariance of the
  // weighted fit of log y on log x with weight w = 1/0.01^2: cov11 = 1 / (w * sum (l - mean l)^2).
  double mean_l = 0.0;
  for (double xi : x) mean_l += std::log(xi) / static_cast<double>(x.size());
  double sxx = 0.0;
  for (double xi : x) sxx += (std::log(xi) - mean_l) * (std::log(xi) - mean_l);
  const double stderr_expected = 0.01 / std::sqrt(sxx);
  CHECK(fit.exponent_stderr == Approx(stderr_expected).epsilon(1e-10));
  CHECK(fit.exponent_ci_hi - fit.exponent_ci_lo ==
        Approx(2.0 * gsl_cdf_tdist_Pinv(0.975, 5.0) * stderr_expected).epsilon(1e-10));
}

TEST_CASE("common: fit_power_law 95 % interval covers the true exponent 95 +- 3 % of the time", "[common]") {
  // Synthetic sets y_i = A x_i^p exp(s eps_i), eps_i ~ N(0, 1), reported sigma_y = s y_i, so that the
  // error of log y is exactly the s the fit assumes. Interval rule (power_law_fit.hpp): t quantile with
  // n - 2 dof times sqrt(cov11 * max(1, chi2/dof)). With Z = (p_hat - p)/sqrt(cov11) ~ N(0, 1)
  // independent of R = chi2/dof ~ chi2_nu/nu, its coverage is E_R P(|Z| < t sqrt(max(1, R))).
  constexpr int sets = 4000;
  constexpr int points = 20;
  constexpr double A = 2.0, p = -3.0, s = 0.1;
  std::vector<double> x(points), y(points), sigma(points);
  for (int i = 0; i < points; ++i) x[i] = std::pow(10.0, 2.0 * i / (points - 1));  // 1 .. 100
  int covered = 0;
  for (int set = 0; set < sets; ++set) {
    auto stream = nvs::realisation_stream(2718, static_cast<std::uint64_t>(set));
    for (int i = 0; i < points; ++i) {
      y[i] = A * std::pow(x[i], p) * std::exp(s * nvs::standard_normal(stream));
      sigma[i] = s * y[i];
    }
    const auto fit = nvs::fit_power_law(x, y, sigma, 0.95);
    covered += fit.exponent_ci_lo <= p && p <= fit.exponent_ci_hi;
  }
  const double coverage = static_cast<double>(covered) / sets;

  const double nu = points - 2;
  const double t = gsl_cdf_tdist_Pinv(0.975, nu);
  constexpr int nodes = 20000;
  double implied = 0.0;
  for (int k = 0; k < nodes; ++k) {
    const double R = gsl_cdf_chisq_Pinv((k + 0.5) / nodes, nu) / nu;
    implied += 1.0 - 2.0 * gsl_cdf_ugaussian_Q(t * std::sqrt(std::max(1.0, R)));
  }
  implied /= nodes;
  INFO("coverage " << coverage << " over " << sets << " sets; implied by the documented rule " << implied);
  CHECK(std::abs(coverage - 0.95) <= 0.03);
  const double se = std::sqrt(implied * (1.0 - implied) / sets);
  CHECK(std::abs(coverage - implied) < bound_in_standard_errors * se);
}

TEST_CASE("common: fit_power_law refuses bad input with InputError", "[common]") {
  const std::vector<double> x{1.0, 2.0, 4.0, 8.0};
  const std::vector<double> y{2.0, 0.25, 2.0 / 64.0, 2.0 / 512.0};
  const std::vector<double> sigma{0.1, 0.01, 0.001, 0.0001};
  REQUIRE_NOTHROW(nvs::fit_power_law(x, y, sigma, 0.95));
  auto with = [](std::vector<double> v, std::size_t i, double value) {
    v[i] = value;
    return v;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto message = [](const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& ss) {
    return input_error_of([&] { nvs::fit_power_law(xs, ys, ss, 0.95); });
  };
  for (double bad : {0.0, -1.0, nan}) {
    INFO("bad value " << bad);
    const auto mx = message(with(x, 2, bad), y, sigma);
    REQUIRE(mx);
    CHECK_THAT(*mx, Catch::Contains("point 2"));
    const auto my = message(x, with(y, 1, bad), sigma);
    REQUIRE(my);
    CHECK_THAT(*my, Catch::Contains("point 1"));
    const auto ms = message(x, y, with(sigma, 3, bad));
    REQUIRE(ms);
    CHECK_THAT(*ms, Catch::Contains("point 3"));
  }
  const std::vector<double> two_x{1.0, 2.0}, two_y{1.0, 0.5}, two_s{0.1, 0.1};
  const auto few = message(two_x, two_y, two_s);
  REQUIRE(few);
  CHECK_THAT(*few, Catch::Contains("at least 3"));
  CHECK_THROWS_AS(nvs::fit_power_law(std::vector<double>{}, std::vector<double>{}, std::vector<double>{}, 0.95),
                  nvs::InputError);
  const std::vector<double> short_sigma{0.1, 0.1, 0.1};
  CHECK_THROWS_AS(nvs::fit_power_law(x, y, short_sigma, 0.95), nvs::InputError);
}

// ----------------------------------------------------------------------------------------- csv_table

TEST_CASE("common: read_numeric_csv reads a good file", "[common]") {
  TempDir dir;
  const auto file = dir.write("good.csv", "\nx, y\n1,2\n\n  3.5 , -4e-3 \r\n1e300,0\n");
  const auto table = nvs::read_numeric_csv(file, {"x", "y"});
  CHECK(table.source == file);
  CHECK(table.header == std::vector<std::string>{"x", "y"});
  REQUIRE(table.rows.size() == 3);
  CHECK(table.rows[0] == std::vector<double>{1.0, 2.0});
  CHECK(table.rows[1] == std::vector<double>{3.5, -4e-3});
  CHECK(table.rows[2] == std::vector<double>{1e300, 0.0});
  CHECK(table.line_numbers == std::vector<int>{3, 5, 6});
  CHECK(table.column("x") == 0);
  CHECK(table.column("y") == 1);
  CHECK(table.column("z") == -1);

  const auto header_only = nvs::read_numeric_csv(dir.write("header.csv", "x,y\n"), {"x", "y"});
  CHECK(header_only.rows.empty());
}

TEST_CASE("common: read_numeric_csv names file, line and expected header for a wrong header", "[common]") {
  TempDir dir;
  const auto file = dir.write("wrong.csv", "x,z\n1,2\n");
  const auto message = input_error_of([&] { nvs::read_numeric_csv(file, {"x", "y"}); });
  REQUIRE(message);
  CHECK_THAT(*message, Catch::Contains(file.string() + ":1:"));
  CHECK_THAT(*message, Catch::Contains("'x,y'"));
  CHECK_THAT(*message, Catch::Contains("x,z"));

  // The header's line number counts leading blank lines.
  const auto late = dir.write("late.csv", "\n\ny,x\n1,2\n");
  const auto late_message = input_error_of([&] { nvs::read_numeric_csv(late, {"x", "y"}); });
  REQUIRE(late_message);
  CHECK_THAT(*late_message, Catch::Contains(late.string() + ":3:"));

  // Too few header columns.
  const auto narrow = dir.write("narrow.csv", "x\n1\n");
  const auto narrow_message = input_error_of([&] { nvs::read_numeric_csv(narrow, {"x", "y"}); });
  REQUIRE(narrow_message);
  CHECK_THAT(*narrow_message, Catch::Contains(narrow.string() + ":1:"));

  const auto empty = dir.write("empty.csv", "");
  const auto empty_message = input_error_of([&] { nvs::read_numeric_csv(empty, {"x", "y"}); });
  REQUIRE(empty_message);
  CHECK_THAT(*empty_message, Catch::Contains(empty.string()));
  CHECK_THAT(*empty_message, Catch::Contains("x,y"));

  const auto missing = dir.path / "does-not-exist.csv";
  const auto missing_message = input_error_of([&] { nvs::read_numeric_csv(missing, {"x", "y"}); });
  REQUIRE(missing_message);
  CHECK_THAT(*missing_message, Catch::Contains(missing.string()));
}

TEST_CASE("common: read_numeric_csv names file:line and column of a bad value", "[common]") {
  TempDir dir;
  struct Case {
    std::string body;  // rows after the header x,y
    std::string line;
    std::string column;
    std::string value;
  };
  const std::vector<Case> cases{
      {"1,2\n3,abc\n", "3", "'y'", "abc"},   {"nan,2\n", "2", "'x'", "nan"},  {"1,2\n\n1,inf\n", "4", "'y'", "inf"},
      {"1.5.2,0\n", "2", "'x'", "1.5.2"},   {"1,\n", "2", "'y'", "''"},       {"1e400,1\n", "2", "'x'", "1e400"},
      {"1,-NaN\n", "2", "'y'", "-NaN"},     {"0x10,1\n", "2", "'x'", "0x10"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const auto file = dir.write("bad" + std::to_string(k++) + ".csv", "x,y\n" + c.body);
    INFO(c.body);
    const auto message = input_error_of([&] { nvs::read_numeric_csv(file, {"x", "y"}); });
    REQUIRE(message);
    CHECK_THAT(*message, Catch::Contains(file.string() + ":" + c.line + ":"));
    CHECK_THAT(*message, Catch::Contains("column " + c.column));
    CHECK_THAT(*message, Catch::Contains(c.value));
  }
}

TEST_CASE("common: read_numeric_csv refuses rows with missing or extra fields", "[common]") {
  TempDir dir;
  const auto missing = dir.write("missing.csv", "x,y,z\n1,2,3\n4,5\n");
  const auto m = input_error_of([&] { nvs::read_numeric_csv(missing, {"x", "y", "z"}); });
  REQUIRE(m);
  CHECK_THAT(*m, Catch::Contains(missing.string() + ":3:"));
  CHECK_THAT(*m, Catch::Contains("2 fields, expected 3"));

  const auto extra = dir.write("extra.csv", "x,y\n1,2,3\n");
  const auto e = input_error_of([&] { nvs::read_numeric_csv(extra, {"x", "y"}); });
  REQUIRE(e);
  CHECK_THAT(*e, Catch::Contains(extra.string() + ":2:"));
  CHECK_THAT(*e, Catch::Contains("3 fields, expected 2"));
}

TEST_CASE("common: read_numeric_csv accepts optional columns and refuses unknown ones", "[common]") {
  TempDir dir;
  const std::vector<std::string> required{"x", "y"}, optional{"w", "z"};
  const auto both = nvs::read_numeric_csv(dir.write("both.csv", "x,y,z,w\n1,2,3,4\n"), required, optional);
  CHECK(both.column("z") == 2);
  CHECK(both.column("w") == 3);
  CHECK(both.rows.at(0) == std::vector<double>{1, 2, 3, 4});
  const auto one = nvs::read_numeric_csv(dir.write("one.csv", "x,y,w\n1,2,3\n"), required, optional);
  CHECK(one.column("w") == 2);
  CHECK(one.column("z") == -1);
  const auto none = nvs::read_numeric_csv(dir.write("none.csv", "x,y\n1,2\n"), required, optional);
  CHECK(none.header.size() == 2);

  const auto unknown = dir.write("unknown.csv", "x,y,q\n1,2,3\n");
  const auto u = input_error_of([&] { nvs::read_numeric_csv(unknown, required, optional); });
  REQUIRE(u);
  CHECK_THAT(*u, Catch::Contains(unknown.string() + ":1:"));
  CHECK_THAT(*u, Catch::Contains("x,y,q"));
  CHECK_THAT(*u, Catch::Contains("w,z"));
  // An optional column cannot replace a required one, nor may required columns be reordered.
  CHECK_THROWS_AS(nvs::read_numeric_csv(dir.write("swap.csv", "x,w\n1,2\n"), required, optional), nvs::InputError);
  CHECK_THROWS_AS(nvs::read_numeric_csv(dir.write("order.csv", "y,x\n1,2\n"), required, optional), nvs::InputError);
  // Without optional columns declared, any extra column is refused.
  CHECK_THROWS_AS(nvs::read_numeric_csv(dir.write("plain.csv", "x,y,w\n1,2,3\n"), required), nvs::InputError);
}

TEST_CASE("common: CsvText round-trips doubles bit for bit through read_numeric_csv", "[common]") {
  const std::vector<double> values{0.1,
                                   1.0 / 3.0,
                                   1e-300,
                                   -2.5e17,
                                   -0.0,
                                   std::numeric_limits<double>::denorm_min(),
                                   std::numeric_limits<double>::min(),
                                   std::numeric_limits<double>::max(),
                                   -std::numeric_limits<double>::max(),
                                   std::nextafter(1.0, 2.0),
                                   123456789012345678.0,
                                   2.0 / 3.0 * 1e-5};
  nvs::CsvText csv({"i", "v", "label"});
  for (std::size_t i = 0; i < values.size(); ++i) {
    csv << static_cast<long long>(i) << values[i] << std::string("7");
    csv.end_row();
  }
  const std::string& text = csv.text();
  CHECK(text.rfind("i,v,label\n0,0.1,7\n1,0.3333333333333333,7\n2,1e-300,7\n", 0) == 0);
  TempDir dir;
  const auto file = dir.path / "roundtrip.csv";
  nvs::write_file_atomically(file, text);
  const auto table = nvs::read_numeric_csv(file, {"i", "v", "label"});
  REQUIRE(table.rows.size() == values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    INFO("value " << nvs::format_double(values[i]));
    CHECK(table.rows[i][0] == static_cast<double>(i));
    CHECK(bits(table.rows[i][1]) == bits(values[i]));
    CHECK(table.rows[i][2] == 7.0);
  }
}

// ------------------------------------------------------------------------------------- number_format

TEST_CASE("common: format_double round-trips random doubles exactly", "[common]") {
  std::mt19937_64 generator(20240601);
  std::uniform_real_distribution<double> ordinary(-1e6, 1e6);
  auto round_trip = [](double value) {
    const std::string text = nvs::format_double(value);
    double back = 0.0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), back);
    return result.ec == std::errc() && result.ptr == text.data() + text.size() && bits(back) == bits(value);
  };
  int failures = 0, tried = 0;
  for (int i = 0; i < 200'000; ++i) {
    const double value = std::bit_cast<double>(generator());  // every exponent, subnormals included
    if (!std::isfinite(value)) continue;
    ++tried;
    if (!round_trip(value)) {
      if (failures++ < 5) FAIL_CHECK("no round trip for " << nvs::format_double(value));
    }
    if (!round_trip(ordinary(generator))) ++failures;
  }
  CHECK(tried > 199'000);
  CHECK(failures == 0);
  CHECK(nvs::format_double(0.1) == "0.1");
  CHECK(nvs::format_double(-2.5) == "-2.5");
  CHECK(nvs::format_double(1e-300) == "1e-300");
  CHECK(nvs::format_double(-0.0) == "-0");
  CHECK(nvs::format_double(std::numeric_limits<double>::quiet_NaN()) == "nan");
  CHECK(nvs::format_double(std::numeric_limits<double>::infinity()) == "inf");
  CHECK(nvs::format_double(-std::numeric_limits<double>::infinity()) == "-inf");
}

// --------------------------------------------------------------------------------------- atomic_file

TEST_CASE("common: write_file_atomically writes the content and leaves no temporary", "[common]") {
  TempDir dir;
  const auto file = dir.path / "out.txt";
  nvs::write_file_atomically(file, "hello\nworld\n");
  CHECK(slurp(file) == "hello\nworld\n");
  CHECK(entries_of(dir.path) == std::vector<std::string>{"out.txt"});

  // Overwrite with binary content, NUL bytes included.
  const std::string binary("a\0b\r\n\xff", 6);
  nvs::write_file_atomically(file, binary);
  CHECK(slurp(file) == binary);
  nvs::write_file_atomically(file, "");
  CHECK(fs::exists(file));
  CHECK(fs::file_size(file) == 0);
  CHECK(entries_of(dir.path) == std::vector<std::string>{"out.txt"});

  const nlohmann::json value = {{"alpha", 0.1}, {"list", {1, 2, 3}}, {"name", "nvs"}};
  const auto json_file = dir.path / "out.json";
  nvs::write_json_atomically(json_file, value);
  const std::string json_text = slurp(json_file);
  REQUIRE(!json_text.empty());
  CHECK(json_text.back() == '\n');
  CHECK(nlohmann::json::parse(json_text) == value);
  CHECK(entries_of(dir.path) == std::vector<std::string>{"out.json", "out.txt"});
}

TEST_CASE("common: write_file_atomically failures throw InputError and change nothing", "[common]") {
  TempDir dir;
  const auto existing = dir.path / "out.txt";
  nvs::write_file_atomically(existing, "original");

  // Into a missing directory.
  const auto into_missing = dir.path / "missing" / "out.txt";
  const auto message = input_error_of([&] { nvs::write_file_atomically(into_missing, "new"); });
  REQUIRE(message);
  CHECK_THAT(*message, Catch::Contains((dir.path / "missing").string()));
  CHECK(!fs::exists(dir.path / "missing"));
  CHECK(slurp(existing) == "original");
  CHECK(entries_of(dir.path) == std::vector<std::string>{"out.txt"});

  // Over an existing directory: the rename fails after the temporary was written; the temporary
  // must be removed and the directory with its content kept.
  const auto sub = dir.path / "sub";
  fs::create_directories(sub);
  nvs::write_file_atomically(sub / "keep.txt", "kept");
  CHECK_THROWS_AS(nvs::write_file_atomically(sub, "new"), nvs::InputError);
  CHECK(fs::is_directory(sub));
  CHECK(slurp(sub / "keep.txt") == "kept");
  CHECK(entries_of(dir.path) == std::vector<std::string>{"out.txt", "sub"});
  CHECK(entries_of(sub) == std::vector<std::string>{"keep.txt"});
}

TEST_CASE("common: ensure_directory creates nested directories", "[common]") {
  TempDir dir;
  const auto nested = dir.path / "a" / "b" / "c";
  nvs::ensure_directory(nested, "--out");
  CHECK(fs::is_directory(nested));
  REQUIRE_NOTHROW(nvs::ensure_directory(nested, "--out"));  // already there
  nvs::write_file_atomically(nested / "f.txt", "x");
  REQUIRE_NOTHROW(nvs::ensure_directory(nested, "--out"));
  CHECK(slurp(nested / "f.txt") == "x");

  const auto blocker = dir.path / "a" / "file";
  nvs::write_file_atomically(blocker, "not a directory");
  for (const auto& target : {blocker, blocker / "below"}) {
    const auto message = input_error_of([&] { nvs::ensure_directory(target, "--out"); });
    REQUIRE(message);
    CHECK_THAT(*message, Catch::Contains("--out"));
    CHECK_THAT(*message, Catch::Contains(target.string()));
  }
  CHECK(slurp(blocker) == "not a directory");
}

// --------------------------------------------------------------------------------------- thread_pool

TEST_CASE("common: parallel_for visits every index exactly once", "[common]") {
  for (unsigned threads : {1u, 2u, 7u}) {
    for (std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{1000}}) {
      INFO("threads " << threads << ", count " << count);
      std::vector<std::atomic<int>> visits(count);
      std::vector<double> slots(count, 0.0);
      std::atomic<unsigned> max_worker{0};
      std::atomic<int> calls{0};
      nvs::parallel_for(count, threads, [&](std::size_t index, unsigned worker) {
        ++calls;  // Catch2 assertions are not thread-safe: record here, check after the join
        if (index >= count) return;
        visits[index].fetch_add(1);
        slots[index] = static_cast<double>(index) * 0.5;
        unsigned seen = max_worker.load();
        while (worker > seen && !max_worker.compare_exchange_weak(seen, worker)) {
        }
      });
      CHECK(calls.load() == static_cast<int>(count));
      int wrong = 0;
      for (std::size_t i = 0; i < count; ++i) wrong += visits[i].load() != 1 || slots[i] != 0.5 * static_cast<double>(i);
      CHECK(wrong == 0);
      CHECK(max_worker.load() < std::max<unsigned>(1u, std::min<unsigned>(threads, static_cast<unsigned>(count))));
    }
  }
}

TEST_CASE("common: parallel_for rethrows a task's exception", "[common]") {
  for (unsigned threads : {1u, 2u, 7u}) {
    INFO("threads " << threads);
    std::vector<std::atomic<int>> visits(1000);
    CHECK_THROWS_WITH(nvs::parallel_for(1000, threads,
                                        [&](std::size_t index, unsigned) {
                                          visits[index].fetch_add(1);
                                          if (index == 500) throw std::runtime_error("task 500 failed");
                                        }),
                      "task 500 failed");
    int repeated = 0;
    for (const auto& v : visits) repeated += v.load() > 1;
    CHECK(repeated == 0);
    CHECK(visits[500].load() == 1);
    // The exception keeps its type.
    CHECK_THROWS_AS(nvs::parallel_for(10, threads,
                                      [](std::size_t index, unsigned) {
                                        if (index == 3) throw nvs::InputError("bad realisation 3");
                                      }),
                    nvs::InputError);
  }
}

TEST_CASE("common: resolve_thread_count", "[common]") {
  CHECK(nvs::resolve_thread_count(0) >= 1);
  CHECK(nvs::resolve_thread_count(0) == std::max(1u, std::thread::hardware_concurrency()));
  CHECK(nvs::resolve_thread_count(1) == 1);
  CHECK(nvs::resolve_thread_count(5) == 5);
}

// ------------------------------------------------------------------------------------------- figures

TEST_CASE("common: figure scripts directory and render_figures outcome", "[common]") {
  const char* previous = std::getenv("NVS_FIGURE_SCRIPTS");
  const std::optional<std::string> saved = previous ? std::optional<std::string>(previous) : std::nullopt;
  ::unsetenv("NVS_FIGURE_SCRIPTS");
  CHECK(fs::path(nvs::figure_scripts_dir()) == fs::path(NVS_SOURCE_DIR) / "scripts" / "figures");

  TempDir dir;
  ::setenv("NVS_FIGURE_SCRIPTS", dir.path.c_str(), 1);
  CHECK(nvs::figure_scripts_dir() == dir.path);
  CHECK_FALSE(nvs::render_figures("no-such-script", dir.path));

  // A script that really runs writes a probe file; render_figures must report true exactly then
  // (false where gnuplot is not installed). The directory name contains a quote, which must survive.
  const auto out = dir.path / "it's here";
  fs::create_directories(out);
  dir.write("probe.gp", "set print dir.'/probe.txt'\nprint 'ok'\nunset print\n");
  const bool rendered = nvs::render_figures("probe", out);
  const auto probe = out / "probe.txt";
  INFO("render_figures returned " << rendered);
  CHECK(rendered == fs::exists(probe));
  if (rendered) CHECK(slurp(probe).rfind("ok", 0) == 0);

  dir.write("broken.gp", "this is not gnuplot syntax (\n");
  CHECK_FALSE(nvs::render_figures("broken", out));

  if (saved) ::setenv("NVS_FIGURE_SCRIPTS", saved->c_str(), 1);
  else ::unsetenv("NVS_FIGURE_SCRIPTS");
}
