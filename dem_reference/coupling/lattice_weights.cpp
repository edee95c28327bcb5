// Trilinear weights to the eight nearest nodes of one lattice of the staggered grid
// (lattice_weights.hpp).
#include "dem_reference/coupling/lattice_weights.hpp"

#include <cmath>

namespace nvs::dem::coupling {

namespace {

double along(const Vec3& v, int a) { return a == 0 ? v.x : a == 1 ? v.y : v.z; }

// The two nodes along one axis and the weight of the upper one.
struct AxisNodes {
  int low = 0, high = 0;
  double upper_weight = 0.0;
};

}  // namespace

bool lattice_weights(const gas::GridShape& grid, const gas::Boundaries& sides, int lattice, const gas::Field& field,
                     const Vec3& point, NodeWeights& out) {
  AxisNodes nodes[3];
  for (int a = 0; a < 3; ++a) {
    const int cells = grid.cells[a];
    const double s_box = (along(point, a) - grid.lower_along(a)) / grid.spacing_along(a);
    if (!(s_box >= 0.0 && s_box <= cells)) return false;
    const bool periodic = gas::side(sides, a, 0).kind == gas::SideKind::periodic;
    const bool faces = lattice == a;  // nodes at whole multiples of h along this axis
    const double s = faces ? s_box : s_box - 0.5;
    int low = static_cast<int>(std::floor(s));
    if (faces && low >= cells) low = cells - 1;  // a point on the last face
    AxisNodes& n = nodes[a];
    n.upper_weight = s - low;
    n.low = low;
    n.high = low + 1;
    if (periodic) {
      n.low = (n.low % cells + cells) % cells;
      n.high = n.high % cells;
    } else if (!faces) {
      // Beyond the first or last cell centre the ghost node's weight goes to its mirror inside.
      if (n.low < 0) n.low = 0;
      if (n.high > cells - 1) n.high = cells - 1;
    }
  }
  int q = 0;
  for (int dk = 0; dk < 2; ++dk)
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di, ++q) {
        const int i = di ? nodes[0].high : nodes[0].low;
        const int j = dj ? nodes[1].high : nodes[1].low;
        const int k = dk ? nodes[2].high : nodes[2].low;
        out.index[q] = field.index(i, j, k);
        out.weight[q] = (di ? nodes[0].upper_weight : 1.0 - nodes[0].upper_weight) *
                        (dj ? nodes[1].upper_weight : 1.0 - nodes[1].upper_weight) *
                        (dk ? nodes[2].upper_weight : 1.0 - nodes[2].upper_weight);
      }
  return true;
}

}  // namespace nvs::dem::coupling
