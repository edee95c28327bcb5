// The Navier double sine series (eq. 6.17-6.19) for D > 0, summed row by row (fixed m, odd n) with
// rigorous bounds on what is left out:
//   inner tail of row m after n <= N:  (|sin alpha_m x| / m) (1/2) J(alpha_m^2, N),
//   J(A, N) = int_N^inf dx / (x g(A + c x^2)),  c = (pi/b)^2,
// because the summand is decreasing in n and odd n are spaced by 2; J is bounded by the closed
// forms obtained from g(lambda) >= T lambda and g(lambda) >= D lambda^2 (the smaller bound holds);
//   outer tail of the rows m > M:  (1/2) int_M^inf Bhat(mu) / mu dmu, with Bhat(m) >= the whole
// row's absolute sum, integrated by GSL's QAGIU (its error estimate is added).
// Rounding: each term carries ~(16 + pi (m + n)) u relative error (the arguments m pi x / a grow with
// m), and the compensated sums add 2u |S|.
#include "plate_mechanics/compensated_sum.hpp"
#include "plate_mechanics/deflection.hpp"

#include "common/gsl_errors.hpp"

#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace nvs::plate {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double unit_roundoff = std::numeric_limits<double>::epsilon() / 2.0;
constexpr long long max_terms = 400'000'000;   // a hard cap on the work; beyond it converged = false
constexpr int inner_check_interval = 16;       // terms between inner tail-bound checks
constexpr int max_passes = 4;                  // passes tightening the absolute target to tol |w|
constexpr double quadrature_rel_tol = 1e-6;
constexpr std::size_t quadrature_limit = 200;

struct RowGeometry {
  double D, T, c;  // c = (pi / b)^2
};

double g_of(const RowGeometry& r, double lambda) { return r.T * lambda + r.D * lambda * lambda; }

// Upper bound on J(A, N) (see the file header).
double inner_tail_integral(const RowGeometry& r, double A, double N) {
  const double z = A / (r.c * N * N);
  double bound = std::numeric_limits<double>::infinity();
  if (r.T > 0.0) bound = std::log1p(z) / (2.0 * r.T * A);
  if (r.D > 0.0) {
    // log1p(z) - z/(1+z) cancels for small z; its alternating series truncated after a positive
    // term is an upper bound there.
    const double bracket = z < 0.1 ? z * z / 2.0 - 2.0 * z * z * z / 3.0 + 0.75 * z * z * z * z
                                   : std::log1p(z) - z / (1.0 + z);
    bound = std::min(bound, bracket / (2.0 * r.D * A * A));
  }
  return bound;
}

// Bhat(mu) / mu: a bound on the absolute row sum sum_n 1/(n g(A + c n^2)) of row mu, over mu.
double row_bound_over_m(double mu, void* params) {
  const auto& r = *static_cast<const std::pair<RowGeometry, double>*>(params);
  const double A = (mu * pi / r.second) * (mu * pi / r.second);
  return (1.0 / g_of(r.first, A + r.first.c) + 0.5 * inner_tail_integral(r.first, A, 1.0)) / mu;
}

struct QuadratureWorkspace {
  gsl_integration_workspace* w =
      require_gsl_allocation(gsl_integration_workspace_alloc(quadrature_limit), "Navier series: the tail-bound quadrature's workspace");
  ~QuadratureWorkspace() { gsl_integration_workspace_free(w); }
};

// Bound on the sum over the rows m > M (odd) of the absolute row sums, times 1/m.
double outer_tail(const RowGeometry& r, double a, long long M) {
  std::pair<RowGeometry, double> params{r, a};
  gsl_function f{&row_bound_over_m, &params};
  QuadratureWorkspace workspace;
  double result = 0.0, abserr = 0.0;
  require_gsl_success(gsl_integration_qagiu(&f, static_cast<double>(M), 0.0, quadrature_rel_tol, quadrature_limit,
                                            workspace.w, &result, &abserr),
                      "Navier series: the tail-bound quadrature from row " + std::to_string(M));
  return 0.5 * (result + abserr);
}

struct PassResult {
  double w, bound;
  long long terms;
};

PassResult sum_to_absolute_target(const StaticLoadCase& load, double x, double y, double target) {
  const RowGeometry r{load.D, load.T, (pi / load.b) * (pi / load.b)};
  const double P = 16.0 * load.p / (pi * pi);
  long long M = 31;
  while (P * outer_tail(r, load.a, M) > 0.5 * target && M < (1LL << 40)) M = 2 * M + 1;
  const double outer = P * outer_tail(r, load.a, M);
  const double row_target = 0.5 * target / static_cast<double>((M + 1) / 2);

  std::vector<double> sin_y;  // sin(beta_n y) for odd n, filled as rows need them
  auto sin_beta = [&](long long n) {
    while (static_cast<long long>(sin_y.size()) <= n / 2) {
      sin_y.push_back(std::sin(static_cast<double>(2 * sin_y.size() + 1) * pi * y / load.b));
    }
    return sin_y[static_cast<std::size_t>(n / 2)];
  };

  CompensatedSum total;
  double inner_tails = 0.0, rounding = 0.0;
  long long terms = 0;
  for (long long m = 1; m <= M && terms < max_terms; m += 2) {
    const double md = static_cast<double>(m);
    const double alpha = md * pi / load.a;
    const double A = alpha * alpha;
    const double s = std::sin(alpha * x);
    const double weight = std::abs(s) / md;
    CompensatedSum row;
    double row_abs = 0.0;
    long long n = 1;
    double row_tail = 0.0;
    for (;; n += 2) {
      const double nd = static_cast<double>(n);
      const double lambda = A + r.c * nd * nd;
      const double term = s * sin_beta(n) / (md * nd * g_of(r, lambda));
      row.add(term);
      row_abs += std::abs(term) * (16.0 + pi * (md + nd));
      ++terms;
      if ((n / 2 + 1) % inner_check_interval == 0 || weight == 0.0) {
        row_tail = weight * 0.5 * inner_tail_integral(r, A, nd);
        if (P * row_tail <= row_target || terms >= max_terms) break;
      }
    }
    total.add(row.value());
    inner_tails += row_tail;
    rounding += row_abs;
  }
  const double w = P * total.value();
  const double bound = P * inner_tails + outer + P * unit_roundoff * rounding + 2.0 * unit_roundoff * std::abs(w);
  return {w, bound, terms};
}

}  // namespace

SeriesDeflection navier_double_series(const StaticLoadCase& load, double x, double y, double tol) {
  SeriesDeflection result;
  result.method = "navier-double-series";
  if (x == 0.0 || x == load.a || y == 0.0 || y == load.b) {
    result.converged = true;  // the rim is pinned: w = 0 exactly
    return result;
  }
  const double P = 16.0 * load.p / (pi * pi);
  const double lambda11 = (pi / load.a) * (pi / load.a) + (pi / load.b) * (pi / load.b);
  // First target: tol times the leading term, which is of the order of w away from the rim.
  double target = tol * P * std::abs(std::sin(pi * x / load.a) * std::sin(pi * y / load.b)) /
                  (load.T * lambda11 + load.D * lambda11 * lambda11);
  long long terms = 0;
  for (int pass = 0; pass < max_passes; ++pass) {
    const PassResult sum = sum_to_absolute_target(load, x, y, target);
    terms += sum.terms;
    result.w = sum.w;
    result.error_estimate = sum.bound;
    result.converged = sum.bound <= tol * std::abs(sum.w);
    if (result.converged || terms >= max_terms || std::abs(sum.w) <= sum.bound) break;
    target = 0.5 * tol * (std::abs(sum.w) - sum.bound);
  }
  result.terms = terms;
  return result;
}

}  // namespace nvs::plate
