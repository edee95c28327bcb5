#include "coarsen2d/cell_boundary.hpp"

#include "common/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace nvs::coarsen2d {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

// Into [-pi, pi).
double wrap(double theta) {
  theta = std::fmod(theta + pi, two_pi);
  if (theta < 0.0) theta += two_pi;
  return theta - pi;
}

// Solutions of a cos(theta) + b sin(theta) = c.
void trig_roots(double a, double b, double c, std::vector<double>& out) {
  const double r = std::hypot(a, b);
  if (!(r > 0.0) || std::abs(c) > r) return;
  const double base = std::atan2(b, a), spread = std::acos(std::clamp(c / r, -1.0, 1.0));
  out.push_back(wrap(base + spread));
  out.push_back(wrap(base - spread));
}

}  // namespace

double BoundaryCurve::rho(double theta) const {
  const double denominator = Q * std::cos(theta - phi) + R;
  return denominator > 0.0 ? P / denominator : inf;
}

BoundaryCurve neighbour_curve(double dx, double dy, double delta, int neighbour) {
  const double d2 = dx * dx + dy * dy;
  return {0.5 * (d2 - delta * delta), std::sqrt(d2), delta, std::atan2(dy, dx), neighbour, delta};
}

BoundaryCurve wall_curve(double distance, double normal_angle) { return {distance, 1.0, 0.0, normal_angle, -1, 0.0}; }

std::vector<Arc> cell_arcs(const std::vector<BoundaryCurve>& curves, bool open_allowed) {
  std::vector<double> cos_phi(curves.size()), sin_phi(curves.size());
  for (std::size_t k = 0; k < curves.size(); ++k) {
    cos_phi[k] = std::cos(curves[k].phi);
    sin_phi[k] = std::sin(curves[k].phi);
  }
  std::vector<double> breaks{-pi};
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const BoundaryCurve& a = curves[k];
    if (std::abs(a.R) < a.Q) {  // the domain's ends, where the denominator vanishes
      const double spread = std::acos(-a.R / a.Q);
      breaks.push_back(wrap(a.phi + spread));
      breaks.push_back(wrap(a.phi - spread));
    }
    for (std::size_t m = k + 1; m < curves.size(); ++m) {
      const BoundaryCurve& b = curves[m];
      trig_roots(a.P * b.Q * cos_phi[m] - b.P * a.Q * cos_phi[k], a.P * b.Q * sin_phi[m] - b.P * a.Q * sin_phi[k],
                 b.P * a.R - a.P * b.R, breaks);
    }
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.push_back(pi);
  std::vector<Arc> arcs;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double t0 = breaks[i], t1 = breaks[i + 1];
    if (!(t1 > t0)) continue;
    const double mid = 0.5 * (t0 + t1), c = std::cos(mid), s = std::sin(mid);
    int best = -1;
    double best_rho = inf;
    for (std::size_t k = 0; k < curves.size(); ++k) {
      const BoundaryCurve& curve = curves[k];
      const double denominator = curve.Q * (c * cos_phi[k] + s * sin_phi[k]) + curve.R;
      if (!(denominator > 0.0)) continue;
      const double r = curve.P / denominator;
      if (r < best_rho) {
        best_rho = r;
        best = static_cast<int>(k);
      }
    }
    if (best < 0) {
      if (open_allowed) return {};
      throw SolverError("cell boundary: no curve bounds the direction theta = " + std::to_string(mid));
    }
    if (!arcs.empty() && arcs.back().curve == best) arcs.back().theta1 = t1;
    else arcs.push_back({t0, t1, best});
  }
  // The cut at -pi is artificial: join the last arc to the first when they lie on one curve.
  if (arcs.size() > 1 && arcs.front().curve == arcs.back().curve) {
    arcs.front().theta0 = arcs.back().theta0 - two_pi;
    arcs.pop_back();
  }
  return arcs;
}

double largest_radius(const std::vector<BoundaryCurve>& curves, const std::vector<Arc>& arcs) {
  double largest = 0.0;
  for (const Arc& arc : arcs) {
    const BoundaryCurve& c = curves[static_cast<std::size_t>(arc.curve)];
    largest = std::max({largest, c.rho(arc.theta0), c.rho(arc.theta1)});
  }
  return largest;
}

std::vector<double> radius_crossings(const BoundaryCurve& curve, double radius, double theta0, double theta1) {
  std::vector<double> out;
  if (!(radius > 0.0)) return out;
  // P / (Q cos(theta - phi) + R) = radius  <=>  cos(theta - phi) = (P / radius - R) / Q.
  const double c = (curve.P / radius - curve.R) / curve.Q;
  if (std::abs(c) >= 1.0) return out;
  const double spread = std::acos(c);
  for (double root : {curve.phi + spread, curve.phi - spread}) {
    for (double shift : {-two_pi, 0.0, two_pi, 2.0 * two_pi}) {
      const double t = root + shift;
      if (t > theta0 && t < theta1) out.push_back(t);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace nvs::coarsen2d
