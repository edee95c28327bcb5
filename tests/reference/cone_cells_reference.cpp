// Brute-force cell integrals of a landscape of equal-slope cones z_i(p) = h_i - s |p - c_i| in the
// box [0, L]^2, for tests only (definitions in cone_cells_reference.hpp).
// Cells: along the ray p = c_i + rho (cos theta, sin theta) the gap g(rho) = z_i(p) - max_j z_j(p)
// is positive at the apex of a visible cone and never increases (each z_i - z_j has derivative
// s (cos phi - 1) <= 0, phi the angle between the ray and p - c_j), so the cell edge r_v(theta) is
// its single root, found by GSL's Brent solver to 1e-15 relative, or the box edge if g stays >= 0
// up to there. The cell is never described by its bisectors or vertices. The theta integrals are
// GSL qags pieces between the angles where the ray's blocker (a neighbour or a wall) changes or
// where r_v crosses the floor radius h_i/s, located by sampling and bisection on that state.
// Envelope volume: int_0^L dx int_0^L max_i z_i dy, qags in y split at every point of the line
// where two cones are equally high on the envelope (found per pair by bisection, no sampling) and
// at the apexes' y; qags in x split where the order of those points changes and at the apexes' x.
// qags, not qag: a kink the splitting misses leaves r_v or the line integral continuous, and qags
// (Gauss-Kronrod 21 with extrapolation) converges through it where qag's roundoff test gives up.
// It shares nothing with coarsen2d.
#include "cone_cells_reference.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace nvs::reference {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// gsl_integration_qags refuses relative tolerances below 50 machine epsilons when epsabs is 0.
constexpr double kMinRelTol = 50.0 * DBL_EPSILON;
// The cell edge along a ray, relative to its distance from the apex.
constexpr double kRootRelTol = 1e-15;
constexpr int kMaxRootIterations = 200;
// Subintervals qags may use; smooth pieces need a handful, an unlocated kink a few dozen.
constexpr std::size_t kQuadLimit = 2000;
// Rays sampled per cone, and vertical lines across the box, to find where a discrete state (the
// ray's blocker, the order of the equal-height points along the line) changes. They only set
// breakpoints, so they must resolve typical cells, not catch every sliver.
constexpr int kAngleSamples = 1024;
constexpr int kLineSamples = 128;
// Breakpoints are bisected to this fraction of their range (2 pi, or L); where exactly a kink
// sits within that only affects how fast qags converges, not what it converges to.
constexpr double kBreakpointRelTol = 1e-14;
// Breakpoints closer than this fraction of their range are merged (see sorted_breaks).
constexpr double kMinPieceRelWidth = 1e-12;
// More state changes than this between two neighbouring samples means the state is noise.
constexpr int kMaxTransitionsPerGap = 64;
// The envelope's y integrals are done this much tighter than its x integral, so that their
// errors stay below the outer tolerance.
constexpr double kInnerTolFactor = 0.1;
// Absolute tolerance of an envelope integral, as a fraction of rel_tol times an upper bound of
// the integral of |z| over its range (max |z| in the box times the length or area): the envelope
// changes sign, so a purely relative tolerance is unreachable where the pieces cancel.
constexpr double kAbsFloorFactor = 0.1;

// Walls, as blocker ids (cones are 0..n-1).
constexpr int kLeftWall = -1;
constexpr int kRightWall = -2;
constexpr int kBottomWall = -3;
constexpr int kTopWall = -4;

// A double in error messages, to all its digits.
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

struct WorkspaceFree {
  void operator()(gsl_integration_workspace* w) const { gsl_integration_workspace_free(w); }
};
using Workspace = std::unique_ptr<gsl_integration_workspace, WorkspaceFree>;

Workspace make_workspace() {
  Workspace w(gsl_integration_workspace_alloc(kQuadLimit));
  if (!w) throw std::runtime_error("cone_cells_reference: cannot allocate a GSL integration workspace");
  return w;
}

struct RootSolverFree {
  void operator()(gsl_root_fsolver* s) const { gsl_root_fsolver_free(s); }
};

// An exception must not unwind through GSL's C frames: the callback catches it, returns NaN and
// keeps the message, and integrate() throws it once qags has returned.
template <class F>
struct Callback {
  F* f;
  std::string failure;
};

template <class F>
double call_guarded(double x, void* params) {
  auto* cb = static_cast<Callback<F>*>(params);
  try {
    return (*cb->f)(x);
  } catch (const std::exception& e) {
    if (cb->failure.empty()) cb->failure = e.what();
    return kNaN;
  }
}

template <class F>
double integrate(F& f, double a, double b, double epsabs, double epsrel, gsl_integration_workspace* w,
                 const std::string& what) {
  Callback<F> cb{&f, {}};
  gsl_function fn{&call_guarded<F>, &cb};
  double result = 0.0, abserr = 0.0;
  const int status = gsl_integration_qags(&fn, a, b, epsabs, epsrel, kQuadLimit, w, &result, &abserr);
  if (!cb.failure.empty()) throw std::runtime_error(cb.failure);
  if (status != GSL_SUCCESS) {
    throw std::runtime_error("cone_cells_reference: qags failed for " + what + " on [" + exact(a) + ", " +
                             exact(b) + "]: " + gsl_strerror(status));
  }
  return result;
}

// Appends to `breaks` the points in (a, b] where state_at changes, given the states at both ends:
// bisection to the first change from a, then again from there until the state at b is reached.
template <class State, class StateAt>
void add_transitions(StateAt& state_at, double a, State sa, double b, const State& sb, double tol,
                     std::vector<double>& breaks) {
  for (int found = 0; !(sa == sb); ++found) {
    if (found == kMaxTransitionsPerGap) {
      throw std::runtime_error("cone_cells_reference: the state changes more than " +
                               std::to_string(kMaxTransitionsPerGap) + " times near " + exact(a));
    }
    double lo = a, hi = b;
    State s_hi = sb;
    while (hi - lo > tol) {
      const double mid = 0.5 * (lo + hi);
      State s_mid = state_at(mid);
      if (s_mid == sa) {
        lo = mid;
      } else {
        hi = mid;
        s_hi = std::move(s_mid);
      }
    }
    breaks.push_back(hi);
    a = hi;
    sa = std::move(s_hi);
  }
}

// Breakpoints in increasing order, with any closer than kMinPieceRelWidth times the range to the
// previous one dropped (the last is kept in place of its predecessor): such a piece holds nothing
// measurable, and qags takes a piece near the width of rounding for a singularity.
std::vector<double> sorted_breaks(std::vector<double> breaks) {
  std::sort(breaks.begin(), breaks.end());
  const double min_gap = kMinPieceRelWidth * (breaks.back() - breaks.front());
  std::vector<double> kept{breaks.front()};
  for (double b : breaks) {
    if (b - kept.back() > min_gap) kept.push_back(b);
  }
  kept.back() = breaks.back();
  return kept;
}

struct Landscape {
  const std::vector<BruteCone>& cones;
  double L, s;
  std::vector<int> visible;  // the cones that can bound a cell; a hidden one is nowhere strictly highest

  int n() const { return static_cast<int>(cones.size()); }
  double z(int j, double x, double y) const {
    const double dx = x - cones[j].x, dy = y - cones[j].y;
    return cones[j].h - s * std::sqrt(dx * dx + dy * dy);
  }
  // max_j z_j over all cones, and the lowest j attaining it.
  std::pair<double, int> envelope(double x, double y) const {
    std::pair<double, int> best{-kInf, -1};
    for (int j = 0; j < n(); ++j) {
      const double zj = z(j, x, y);
      if (zj > best.first) best = {zj, j};
    }
    return best;
  }
  // Upper bound of |z| in the box, the scale of the envelope's absolute tolerances.
  double z_scale() const {
    double h_max = 0.0;
    for (const BruteCone& c : cones) h_max = std::max(h_max, std::abs(c.h));
    return h_max + s * L * std::numbers::sqrt2;
  }
};

void validate(const std::vector<BruteCone>& cones, double L, double tan_alpha, double rel_tol) {
  const std::string where = "cone_cells_reference: ";
  if (!(L > 0.0) || !std::isfinite(L)) throw std::invalid_argument(where + "L must be positive and finite");
  if (!(tan_alpha > 0.0) || !std::isfinite(tan_alpha)) {
    throw std::invalid_argument(where + "tan_alpha must be positive and finite");
  }
  if (!(rel_tol >= kMinRelTol && rel_tol < 1.0)) {
    throw std::invalid_argument(where + "rel_tol must be in [50 DBL_EPSILON, 1)");
  }
  if (cones.empty()) throw std::invalid_argument(where + "need at least one cone");
  for (std::size_t i = 0; i < cones.size(); ++i) {
    const BruteCone& c = cones[i];
    if (!std::isfinite(c.h) || !(c.x >= 0.0 && c.x <= L) || !(c.y >= 0.0 && c.y <= L)) {
      throw std::invalid_argument(where + "cone " + std::to_string(i) +
                                  " has its apex outside [0, L]^2 or a non-finite height");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (c.x == cones[j].x && c.y == cones[j].y && c.h == cones[j].h) {
        throw std::invalid_argument(where + "cones " + std::to_string(j) + " and " + std::to_string(i) +
                                    " are identical, so their cells are undefined");
      }
    }
  }
}

Landscape make_landscape(const std::vector<BruteCone>& cones, double L, double tan_alpha) {
  Landscape land{cones, L, tan_alpha, {}};
  // Hidden: h_i <= z_j(c_i) for some j. Then z_i <= z_j everywhere (triangle inequality), so the
  // cone never bounds another cell.
  for (int i = 0; i < land.n(); ++i) {
    bool hidden = false;
    for (int j = 0; j < land.n() && !hidden; ++j) {
      hidden = j != i && cones[i].h <= land.z(j, cones[i].x, cones[i].y);
    }
    if (!hidden) land.visible.push_back(i);
  }
  return land;
}

// What ends a ray from an apex: its length and blocker (a cone index or a wall id).
struct Ray {
  double rho;
  int blocker;
};

// Distance from (x, y) inside the box to its edge along the unit vector (ux, uy), and which wall.
Ray box_exit(double x, double y, double ux, double uy, double L) {
  Ray exit{kInf, kLeftWall};
  const auto consider = [&exit](double rho, int wall) {
    if (rho < exit.rho) exit = {rho, wall};
  };
  if (ux > 0.0) consider((L - x) / ux, kRightWall);
  if (ux < 0.0) consider(-x / ux, kLeftWall);
  if (uy > 0.0) consider((L - y) / uy, kTopWall);
  if (uy < 0.0) consider(-y / uy, kBottomWall);
  return exit;
}

// Casts rays from the apex of one visible cone.
class RayCaster {
 public:
  RayCaster(const Landscape& land, int cone) : land_(land), cone_(cone) {
    if (!solver_) throw std::runtime_error("cone_cells_reference: cannot allocate a GSL Brent solver");
  }

  Ray cast(double theta) {
    ux_ = std::cos(theta);
    uy_ = std::sin(theta);
    const BruteCone& c = land_.cones[cone_];
    const Ray wall = box_exit(c.x, c.y, ux_, uy_, land_.L);
    if (wall.rho <= 0.0 || gap(wall.rho) >= 0.0) return wall;

    // gap(0) > 0 > gap(wall.rho), and gap never increases: one root, the first point where
    // another cone is higher.
    gsl_function fn{&gap_callback, this};
    int status = gsl_root_fsolver_set(solver_.get(), &fn, 0.0, wall.rho);
    for (int iter = 0; status == GSL_SUCCESS; ++iter) {
      if (iter == kMaxRootIterations) {
        throw std::runtime_error("cone_cells_reference: Brent did not converge for cone " +
                                 std::to_string(cone_) + " at theta = " + exact(theta));
      }
      status = gsl_root_fsolver_iterate(solver_.get());
      if (status != GSL_SUCCESS) break;
      const double lo = gsl_root_fsolver_x_lower(solver_.get());
      const double hi = gsl_root_fsolver_x_upper(solver_.get());
      if (gsl_root_test_interval(lo, hi, 0.0, kRootRelTol) == GSL_SUCCESS) {
        // Beyond the root (at hi, gap <= 0) the highest other cone is the one that ends the ray.
        return {gsl_root_fsolver_root(solver_.get()), highest_other(hi).second};
      }
    }
    throw std::runtime_error("cone_cells_reference: Brent failed for cone " + std::to_string(cone_) +
                             " at theta = " + exact(theta) + ": " + gsl_strerror(status));
  }

 private:
  // max_j z_j over the other visible cones at distance rho along the current ray, and that j.
  std::pair<double, int> highest_other(double rho) const {
    const BruteCone& c = land_.cones[cone_];
    const double x = c.x + rho * ux_, y = c.y + rho * uy_;
    std::pair<double, int> best{-kInf, -1};
    for (int j : land_.visible) {
      if (j == cone_) continue;
      const double zj = land_.z(j, x, y);
      if (zj > best.first) best = {zj, j};
    }
    return best;
  }

  // z_i - max_j z_j along the ray; |p - c_i| = rho exactly.
  double gap(double rho) const { return land_.cones[cone_].h - land_.s * rho - highest_other(rho).first; }

  static double gap_callback(double rho, void* self) { return static_cast<const RayCaster*>(self)->gap(rho); }

  const Landscape& land_;
  int cone_;
  double ux_ = 1.0, uy_ = 0.0;
  std::unique_ptr<gsl_root_fsolver, RootSolverFree> solver_{gsl_root_fsolver_alloc(gsl_root_fsolver_brent)};
};

// The discrete state of a ray that the integrands' smoothness depends on.
struct RayState {
  int blocker;
  bool beyond_floor;  // r_v > h/s: the material integrand is capped at the floor radius
  bool operator==(const RayState&) const = default;
};

BruteCell integrate_cell(const Landscape& land, int cone, double rel_tol, gsl_integration_workspace* w) {
  const double h = land.cones[cone].h, s = land.s;
  const double floor_radius = h / s;
  RayCaster caster(land, cone);
  const auto rv = [&caster](double t) { return caster.cast(t).rho; };
  auto state_at = [&](double t) {
    const Ray r = caster.cast(t);
    return RayState{r.blocker, r.rho > floor_radius};
  };

  std::vector<double> breaks{0.0, kTwoPi};
  const double angle_tol = kBreakpointRelTol * kTwoPi;
  double t_prev = 0.0;
  RayState s_prev = state_at(t_prev);
  for (int k = 1; k <= kAngleSamples; ++k) {
    const double t = kTwoPi * k / kAngleSamples;
    const RayState s_t = state_at(t);
    add_transitions(state_at, t_prev, s_prev, t, s_t, angle_tol, breaks);
    t_prev = t;
    s_prev = s_t;
  }
  breaks = sorted_breaks(std::move(breaks));

  auto area_f = [&](double t) {
    const double r = rv(t);
    return 0.5 * r * r;
  };
  auto i3_f = [&](double t) {
    const double r = rv(t);
    return r * r * r;
  };
  auto ic_f = [&](double t) {
    const double r = rv(t);
    return r * r * std::cos(t);
  };
  auto is_f = [&](double t) {
    const double r = rv(t);
    return r * r * std::sin(t);
  };
  auto volume_f = [&](double t) {
    const double r = rv(t);
    return r * r * (0.5 * h - s * r / 3.0);
  };
  auto material_f = [&](double t) {
    // A cone with h <= 0 is all below the floor: no material.
    const double r = std::max(0.0, std::min(rv(t), floor_radius));
    return r * r * (0.5 * h - s * r / 3.0);
  };

  BruteCell cell;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double a = breaks[k], b = breaks[k + 1];
    const double area = integrate(area_f, a, b, 0.0, rel_tol, w, "area");
    const double i3 = integrate(i3_f, a, b, 0.0, rel_tol, w, "I3");
    // Ic, Is and the volume can cancel; their tolerance is relative to the integral of their
    // absolute value, bounded by 2 area and |h| area + s I3/3. The material integrand is >= 0.
    cell.area += area;
    cell.I3 += i3;
    cell.Ic += integrate(ic_f, a, b, rel_tol * 2.0 * area, rel_tol, w, "Ic");
    cell.Is += integrate(is_f, a, b, rel_tol * 2.0 * area, rel_tol, w, "Is");
    cell.volume +=
        integrate(volume_f, a, b, rel_tol * (std::abs(h) * area + s * i3 / 3.0), rel_tol, w, "volume");
    cell.material += integrate(material_f, a, b, 0.0, rel_tol, w, "material");
  }
  return cell;
}

// A point on a vertical line where two visible cones are equally high.
struct Crossing {
  double y;
  int pair;  // j * n + k for the cones j < k
};

// The envelope along the vertical line at x.
class EnvelopeLine {
 public:
  EnvelopeLine(const Landscape& land, double rel_tol)
      : land_(land), rel_tol_(rel_tol), w_(make_workspace()) {}

  // Every y in [0, L] where two visible cones are equally high and no other is higher, in
  // increasing y: the argmax can only change at one of them. On a line, z_j - z_k =
  // (h_j - h_k) - s (d_j - d_k) takes each value at most twice (a line meets a branch of the
  // hyperbola d_j - d_k = const at most twice), so it has at most one extremum; splitting [0, L]
  // there leaves monotone pieces with at most one root each, found by bisection on the sign.
  // No sampling, so no sliver of a cell is missed.
  std::vector<Crossing> crossings(double x) const {
    std::vector<Crossing> found;
    const std::vector<int>& vis = land_.visible;
    for (std::size_t a = 0; a < vis.size(); ++a) {
      for (std::size_t b = a + 1; b < vis.size(); ++b) pair_crossings(x, vis[a], vis[b], found);
    }
    std::sort(found.begin(), found.end(), [](const Crossing& p, const Crossing& q) { return p.y < q.y; });
    return found;
  }

  // The pairs of the crossings along the line, in increasing y: this changes, and the line
  // integral stops being smooth in x, where a crossing enters or leaves the box, two crossings of
  // one pair are born or merge (the line is tangent to their boundary), or crossings of different
  // pairs pass each other (e.g. at a cell vertex).
  std::vector<int> crossing_order(double x) const {
    std::vector<int> order;
    for (const Crossing& c : crossings(x)) order.push_back(c.pair);
    return order;
  }

  // int_0^L max_i z_i(x, y) dy, split at the crossings and at each apex's y (where a cone is
  // nearly kinked when x is near its apex).
  double integral(double x) const {
    std::vector<double> breaks{0.0, land_.L};
    for (int i : land_.visible) breaks.push_back(land_.cones[i].y);
    for (const Crossing& c : crossings(x)) breaks.push_back(c.y);
    breaks = sorted_breaks(std::move(breaks));

    auto z_max = [&](double y) { return land_.envelope(x, y).first; };
    const double tol = std::max(kInnerTolFactor * rel_tol_, kMinRelTol);
    const double z_scale = land_.z_scale();
    double sum = 0.0;
    for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
      const double a = breaks[k], b = breaks[k + 1];
      sum += integrate(z_max, a, b, tol * kAbsFloorFactor * z_scale * (b - a), tol, w_.get(),
                       "the envelope along x = " + exact(x));
    }
    return sum;
  }

 private:
  void pair_crossings(double x, int j, int k, std::vector<Crossing>& found) const {
    const double L = land_.L, tol = kBreakpointRelTol * L;
    const BruteCone &cj = land_.cones[j], &ck = land_.cones[k];
    // d(z_j - z_k)/dy = s ((y - y_k)/d_k - (y - y_j)/d_j); a zero distance (the line through an
    // apex, at the apex) counts as a zero direction cosine.
    const auto cosine = [x](const BruteCone& c, double y) {
      const double dx = x - c.x, dy = y - c.y, d = std::sqrt(dx * dx + dy * dy);
      return d > 0.0 ? dy / d : 0.0;
    };
    auto rising = [&](double y) { return cosine(ck, y) > cosine(cj, y); };
    auto j_higher = [&](double y) { return land_.z(j, x, y) > land_.z(k, x, y); };

    std::vector<double> ends{0.0, L};
    add_transitions(rising, 0.0, rising(0.0), L, rising(L), tol, ends);
    ends = sorted_breaks(std::move(ends));
    std::vector<double> roots;
    for (std::size_t m = 0; m + 1 < ends.size(); ++m) {
      add_transitions(j_higher, ends[m], j_higher(ends[m]), ends[m + 1], j_higher(ends[m + 1]), tol, roots);
    }
    for (double y : roots) {
      const int top = land_.envelope(x, y).second;
      if (top == j || top == k) found.push_back({y, j * land_.n() + k});
    }
  }

  const Landscape& land_;
  double rel_tol_;
  Workspace w_;
};

}  // namespace

std::vector<BruteCell> brute_force_cells(const std::vector<BruteCone>& cones, double L, double tan_alpha,
                                         double rel_tol) {
  validate(cones, L, tan_alpha, rel_tol);
  const Landscape land = make_landscape(cones, L, tan_alpha);
  const Workspace w = make_workspace();
  std::vector<BruteCell> cells(cones.size(), BruteCell{true, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
  for (int i : land.visible) cells[i] = integrate_cell(land, i, rel_tol, w.get());
  return cells;
}

double brute_force_envelope_volume(const std::vector<BruteCone>& cones, double L, double tan_alpha,
                                   double rel_tol) {
  validate(cones, L, tan_alpha, rel_tol);
  const Landscape land = make_landscape(cones, L, tan_alpha);
  const EnvelopeLine line(land, rel_tol);
  const Workspace w = make_workspace();

  // An event the sampling misses (two that undo each other between samples) leaves a weak
  // singularity in the line integral, which qags converges through.
  std::vector<double> breaks{0.0, L};
  for (int i : land.visible) breaks.push_back(cones[i].x);
  auto order_at = [&line](double x) { return line.crossing_order(x); };
  double x_prev = 0.0;
  std::vector<int> order_prev = order_at(x_prev);
  for (int k = 1; k <= kLineSamples; ++k) {
    const double x = L * k / kLineSamples;
    std::vector<int> order = order_at(x);
    add_transitions(order_at, x_prev, order_prev, x, order, kBreakpointRelTol * L, breaks);
    x_prev = x;
    order_prev = std::move(order);
  }
  breaks = sorted_breaks(std::move(breaks));

  auto line_integral = [&line](double x) { return line.integral(x); };
  const double z_scale = land.z_scale();
  double volume = 0.0;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double a = breaks[k], b = breaks[k + 1];
    volume += integrate(line_integral, a, b, rel_tol * kAbsFloorFactor * z_scale * L * (b - a), rel_tol,
                        w.get(), "envelope in x");
  }
  return volume;
}

}  // namespace nvs::reference
