// A point's nodes on the cell centres and on the faces along each axis (lattice_weights.hpp).
#include "dem_reference/coupling/lattice_weights.hpp"

#include <cmath>

namespace nvs::dem::coupling {

namespace {

double along(const Vec3& v, int a) { return a == 0 ? v.x : a == 1 ? v.y : v.z; }

// The nodes along one axis of `cells` cells, at position s in cell widths from the lower side:
// faces lie at whole multiples, centres half a cell above them.
AxisNodes nodes_along(double s_box, int cells, bool periodic, bool faces) {
  const double s = faces ? s_box : s_box - 0.5;
  int low = static_cast<int>(std::floor(s));
  if (faces && low >= cells) low = cells - 1;  // a point on the last face
  AxisNodes n{low, low + 1, s - low};
  if (periodic) {
    n.low = (n.low % cells + cells) % cells;
    n.high = n.high % cells;
  } else if (!faces) {
    // Beyond the first or last cell centre the ghost node's weight goes to its mirror inside.
    if (n.low < 0) n.low = 0;
    if (n.high > cells - 1) n.high = cells - 1;
  }
  return n;
}

}  // namespace

bool point_nodes(const gas::GridShape& grid, const gas::Boundaries& sides, const Vec3& point, PointNodes& out) {
  for (int a = 0; a < 3; ++a) {
    const int cells = grid.cells[a];
    const double s_box = (along(point, a) - grid.lower_along(a)) / grid.spacing_along(a);
    if (!(s_box >= 0.0 && s_box <= cells)) return false;
    const bool periodic = gas::side(sides, a, 0).kind == gas::SideKind::periodic;
    out.centre[a] = nodes_along(s_box, cells, periodic, false);
    out.face[a] = nodes_along(s_box, cells, periodic, true);
  }
  return true;
}

}  // namespace nvs::dem::coupling
