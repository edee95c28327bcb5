// The boundary of one cone's cell seen from its apex (docs/design.md section 5.1, thesis chapter 4,
// appendix B). Every piece of boundary has, along the ray p = c_i + rho (cos theta, sin theta),
// the form
//     rho(theta) = P / (Q cos(theta - phi) + R)   where the denominator is positive,
// a conic with a focus at the apex:
//   neighbour j:  P = (|d|^2 - delta^2) / 2, Q = |d|, R = delta, phi = angle of d,
//                 d = c_j - c_i, delta = w_j - w_i (the hyperbola branch of the Apollonius bisector);
//   wall:         P = distance to the wall, Q = 1, R = 0, phi = the wall's outward normal.
// r_v(theta) is the smallest of them. Two curves cross where a cos(theta) + b sin(theta) = c, solved
// in closed form, so the cell boundary splits exactly into arcs, each on one curve, between those
// crossings and the curves' domain ends; no angle is sampled. cell_arcs finds them by walking once
// around the apex (K crossings per arc); a degenerate vertex falls back to all K^2 crossings.
#pragma once

#include <vector>

namespace nvs::coarsen2d {

struct BoundaryCurve {
  double P = 0.0, Q = 0.0, R = 0.0, phi = 0.0;
  double cos_phi = 1.0, sin_phi = 0.0;
  int neighbour = -1;  // site index of the neighbour, or -1 for a wall
  double delta = 0.0;  // w_j - w_i (neighbours only)

  // +infinity outside the curve's domain.
  double rho(double theta) const;
};

BoundaryCurve neighbour_curve(double dx, double dy, double delta, int neighbour);
BoundaryCurve wall_curve(double distance, double normal_angle);

struct Arc {
  double theta0 = 0.0, theta1 = 0.0;  // theta0 < theta1 <= pi, theta1 - theta0 <= 2 pi (theta0 may lie below -pi)
  int curve = 0;                      // index into the curves
};

// The arcs of r_v(theta) = min_k rho_k(theta) over a full turn, in angular order. If some direction
// is bounded by no curve (an open cell), returns no arcs when open_allowed, else SolverError (a cell
// inside a box is always closed).
std::vector<Arc> cell_arcs(const std::vector<BoundaryCurve>& curves, bool open_allowed = false);

// The largest r_v on the arcs (on each arc rho is largest at an end: its denominator is smallest
// there, since an arc never contains the direction opposite to the curve's focus axis; on a wall
// through the apex it is 0).
double largest_radius(const std::vector<BoundaryCurve>& curves, const std::vector<Arc>& arcs);

// Whether a cone left out of a cell's boundary comes closer to the apex than r_v somewhere on its
// arcs: then it cuts into the cell, which the arcs (computed without it) do not know. Exact: on each
// arc the difference of the reciprocals 1/rho is a sinusoid, whose largest value there is at an end
// or at its crest. Arcs on a wall through the apex (rho = 0) hold nothing to cut into.
class CellReach {
 public:
  CellReach(const std::vector<BoundaryCurve>& curves, const std::vector<Arc>& arcs);
  // The cone at d = (dx, dy) from the apex, delta = w_j - w_i (as for neighbour_curve).
  bool reached_by(double dx, double dy, double delta) const;

 private:
  struct Piece {
    double a, b, e;                  // 1/rho = a cos(theta) + b sin(theta) + e on this arc
    double c0, s0, c1, s1;           // the directions of the arc's ends
    double span;                     // theta1 - theta0
  };
  std::vector<Piece> pieces_;
};

// Angles in (theta0, theta1) where curve k crosses the circle rho = radius, sorted.
std::vector<double> radius_crossings(const BoundaryCurve& curve, double radius, double theta0, double theta1);

}  // namespace nvs::coarsen2d
