#include "coarsen2d/cell_boundary.hpp"

#include "common/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace nvs::coarsen2d {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();
// Crossings closer than this (in diamond angle, about radians) are one vertex; there the entering
// curve is the one rising fastest, and a tie in that too (within slope_tie of the difference's
// amplitude) is degenerate.
constexpr double angle_tie = 1e-12;
constexpr double slope_tie = 1e-9;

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

// Every crossing of every pair of curves, sorted, and the lowest curve between consecutive ones:
// O(K^2) crossings and O(K^3) evaluations, robust at every degeneracy.
std::vector<Arc> arcs_by_all_crossings(const std::vector<BoundaryCurve>& curves, bool open_allowed) {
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
      trig_roots(a.P * b.Q * b.cos_phi - b.P * a.Q * a.cos_phi, a.P * b.Q * b.sin_phi - b.P * a.Q * a.sin_phi,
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
      const double denominator = curve.Q * (c * curve.cos_phi + s * curve.sin_phi) + curve.R;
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

}  // namespace

double BoundaryCurve::rho(double theta) const {
  const double denominator = Q * std::cos(theta - phi) + R;
  return denominator > 0.0 ? P / denominator : inf;
}

BoundaryCurve neighbour_curve(double dx, double dy, double delta, int neighbour) {
  const double d2 = dx * dx + dy * dy;
  const double d = std::sqrt(d2);
  return {0.5 * (d2 - delta * delta), d, delta, std::atan2(dy, dx), dx / d, dy / d, neighbour, delta};
}

BoundaryCurve wall_curve(double distance, double normal_angle) {
  return {distance, 1.0, 0.0, normal_angle, std::cos(normal_angle), std::sin(normal_angle), -1, 0.0};
}

namespace {

// 1 / rho_k(theta) = A_k cos(theta - phi_k) + B_k with A = Q / P, B = R / P, not positive outside
// the curve's domain: r_v is the reciprocal of the upper envelope of these sinusoids.
struct Reciprocal {
  double a, b, e;  // a cos(theta) + b sin(theta) + e

  double at(double c, double s) const { return a * c + b * s + e; }
};

// A direction (cos, sin) seen from the direction `from`: its angle ahead of it, in [0, 2 pi).
double angle_ahead(double c, double s, double from_c, double from_s) {
  const double ahead = std::atan2(s * from_c - c * from_s, c * from_c + s * from_s);
  return ahead < 0.0 ? ahead + two_pi : ahead;
}

// The same order without a trigonometric function: the "diamond angle" in [0, 4), monotone in the
// angle and within a factor 2 of proportional to it.
double diamond_ahead(double c, double s, double from_c, double from_s) {
  const double x = c * from_c + s * from_s, y = s * from_c - c * from_s;
  if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (y - x);
  return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

// Where a cos + b sin + e rises through zero (falls, with falling), as a direction: the angle
// atan2(b, a) -+ acos(-e / r). False if it never crosses zero.
bool zero_direction(const Reciprocal& g, bool falling, double& c, double& s) {
  const double r2 = g.a * g.a + g.b * g.b;
  if (!(r2 > 0.0) || g.e * g.e >= r2) return false;
  const double r = std::sqrt(r2), cos_spread = -g.e / r, sin_spread = std::sqrt(std::max(0.0, 1.0 - cos_spread * cos_spread));
  const double cos_base = g.a / r, sin_base = g.b / r, turn = falling ? sin_spread : -sin_spread;
  c = cos_base * cos_spread - sin_base * turn;
  s = sin_base * cos_spread + cos_base * turn;
  return true;
}

// The upper envelope walked once around the circle: from the curve on top, the next is the one whose
// difference from it rises through zero first; O(K) crossings per arc instead of all K^2 pairs, and
// one arctangent per arc. No arcs when the top falls to zero (an open cell); std::nullopt when two
// curves enter at one vertex equally fast or an arc's middle is not on top: the caller then takes
// arcs_by_all_crossings.
std::optional<std::vector<Arc>> arcs_by_envelope_walk(const std::vector<BoundaryCurve>& curves) {
  std::vector<Reciprocal> u;
  u.reserve(curves.size());
  for (const BoundaryCurve& k : curves) {
    if (!(k.P > 0.0)) return std::nullopt;  // a wall through the apex
    const double amplitude = k.Q / k.P;
    u.push_back({amplitude * k.cos_phi, amplitude * k.sin_phi, k.R / k.P});
  }
  auto top_at = [&](double c, double s, double& value) {
    int best = -1;
    value = -inf;
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double v = u[k].at(c, s);
      if (v > value) value = v, best = static_cast<int>(k);
    }
    return best;
  };
  double value = 0.0;
  int current = top_at(-1.0, 0.0, value);
  if (!(value > 0.0)) return std::vector<Arc>{};
  std::vector<Arc> arcs;
  const std::size_t max_arcs = 4 * u.size() + 8;
  double theta = -pi, cos_theta = -1.0, sin_theta = 0.0;
  while (theta < pi) {
    const Reciprocal& top = u[static_cast<std::size_t>(current)];
    double next = inf, rate = -inf, next_c = 0.0, next_s = 0.0;
    int entering = -1;
    for (std::size_t k = 0; k < u.size(); ++k) {
      if (static_cast<int>(k) == current) continue;
      const Reciprocal g{u[k].a - top.a, u[k].b - top.b, u[k].e - top.e};
      double c = 0.0, s = 0.0;
      if (!zero_direction(g, false, c, s)) continue;
      double ahead = diamond_ahead(c, s, cos_theta, sin_theta);
      if (!(ahead > 0.0)) ahead = 4.0;
      if (ahead > next + angle_tie) continue;
      const double slope = -g.a * s + g.b * c;  // g' at the crossing
      if (ahead >= next - angle_tie) {
        if (std::abs(slope - rate) <= slope_tie * std::sqrt(g.a * g.a + g.b * g.b)) return std::nullopt;
        if (slope < rate) continue;
      }
      next = std::min(next, ahead);
      rate = slope;
      entering = static_cast<int>(k);
      next_c = c, next_s = s;
    }
    double end_c = 0.0, end_s = 0.0;
    if (zero_direction(top, true, end_c, end_s) && diamond_ahead(end_c, end_s, cos_theta, sin_theta) < next) {
      return std::vector<Arc>{};
    }
    if (entering < 0) return std::nullopt;
    const double next_theta = theta + angle_ahead(next_c, next_s, cos_theta, sin_theta);
    const double end = std::min(next_theta, pi);
    if (!arcs.empty() && arcs.back().curve == current) arcs.back().theta1 = end;
    else arcs.push_back({theta, end, current});
    if (arcs.size() > max_arcs) return std::nullopt;
    theta = next_theta, cos_theta = next_c, sin_theta = next_s;
    current = entering;
  }
  for (const Arc& arc : arcs) {
    const double middle = 0.5 * (arc.theta0 + arc.theta1);
    if (top_at(std::cos(middle), std::sin(middle), value) != arc.curve || !(value > 0.0)) return std::nullopt;
  }
  if (arcs.size() > 1 && arcs.front().curve == arcs.back().curve) {
    arcs.front().theta0 = arcs.back().theta0 - two_pi;
    arcs.pop_back();
  }
  return arcs;
}

}  // namespace

std::vector<Arc> cell_arcs(const std::vector<BoundaryCurve>& curves, bool open_allowed) {
  if (auto arcs = arcs_by_envelope_walk(curves); arcs && (!arcs->empty() || open_allowed)) return *arcs;
  return arcs_by_all_crossings(curves, open_allowed);
}

double largest_radius(const std::vector<BoundaryCurve>& curves, const std::vector<Arc>& arcs) {
  double largest = 0.0;
  for (const Arc& arc : arcs) {
    const BoundaryCurve& c = curves[static_cast<std::size_t>(arc.curve)];
    if (!(c.P > 0.0)) continue;  // a wall through the apex: rho = 0
    largest = std::max({largest, c.rho(arc.theta0), c.rho(arc.theta1)});
  }
  return largest;
}

CellReach::CellReach(const std::vector<BoundaryCurve>& curves, const std::vector<Arc>& arcs) {
  for (const Arc& arc : arcs) {
    const BoundaryCurve& k = curves[static_cast<std::size_t>(arc.curve)];
    if (!(k.P > 0.0)) continue;
    const double amplitude = k.Q / k.P;
    pieces_.push_back({amplitude * k.cos_phi, amplitude * k.sin_phi, k.R / k.P, std::cos(arc.theta0), std::sin(arc.theta0),
                       std::cos(arc.theta1), std::sin(arc.theta1), arc.theta1 - arc.theta0});
  }
}

bool CellReach::reached_by(double dx, double dy, double delta) const {
  const double P = 0.5 * (dx * dx + dy * dy - delta * delta);
  if (!(P > 0.0)) return delta > 0.0;  // the apex is under the other cone (or on its rim)
  const double a_other = dx / P, b_other = dy / P, e_other = delta / P;
  for (const Piece& piece : pieces_) {
    const double a = a_other - piece.a, b = b_other - piece.b, e = e_other - piece.e;
    const double crest = std::sqrt(a * a + b * b);
    if (!(e + crest > 0.0)) continue;
    if (a * piece.c0 + b * piece.s0 + e > 0.0 || a * piece.c1 + b * piece.s1 + e > 0.0) return true;
    // The crest, in direction (a, b), inside the arc: ahead of its start by less than its end is.
    if (piece.span >= two_pi || diamond_ahead(a, b, piece.c0, piece.s0) < diamond_ahead(piece.c1, piece.s1, piece.c0, piece.s0)) {
      return true;
    }
  }
  return false;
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
