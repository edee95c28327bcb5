// The staggered Cartesian grid of the gas phase (thesis section 2.5.1): scalars (pressure, density,
// porosity) at the centres of nx x ny x nz cells, each velocity component on the faces normal to it.
// Cell (i, j, k) spans lower + [i, i+1] dx along x, and so on; the x-face with index i lies at
// x = lower.x + i dx, between cells i-1 and i. Fields carry two layers of ghost values around the
// domain (the width of the flux limiter's stencil), filled by gas_boundaries.
#pragma once

#include "dem_reference/vec3.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace nvs::dem::gas {

struct GridShape {
  std::array<int, 3> cells{1, 1, 1};
  Vec3 lower, spacing;  // m
  double cell_volume() const { return spacing.x * spacing.y * spacing.z; }
  double spacing_along(int axis) const { return axis == 0 ? spacing.x : axis == 1 ? spacing.y : spacing.z; }
  double lower_along(int axis) const { return axis == 0 ? lower.x : axis == 1 ? lower.y : lower.z; }
  std::size_t cell_count() const { return static_cast<std::size_t>(cells[0]) * cells[1] * cells[2]; }
};

inline constexpr int ghost_layers = 2;

// Values on a lattice of n[0] x n[1] x n[2] points (cells, or the faces of one axis) with
// ghost_layers more on each side; index -ghost_layers .. n + ghost_layers - 1 along each axis.
class Field {
 public:
  Field() = default;
  Field(std::array<int, 3> n, double value) : n_(n) {
    for (int a = 0; a < 3; ++a) padded_[a] = n[a] + 2 * ghost_layers;
    values_.assign(static_cast<std::size_t>(padded_[0]) * padded_[1] * padded_[2], value);
  }
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k + ghost_layers) * padded_[1] + (j + ghost_layers)) * padded_[0] + (i + ghost_layers);
  }
  double& operator()(int i, int j, int k) { return values_[index(i, j, k)]; }
  double operator()(int i, int j, int k) const { return values_[index(i, j, k)]; }
  const std::array<int, 3>& points() const { return n_; }
  // Stride in the stored array of one step along `axis`.
  std::size_t stride(int axis) const {
    return axis == 0 ? 1 : axis == 1 ? static_cast<std::size_t>(padded_[0]) : static_cast<std::size_t>(padded_[0]) * padded_[1];
  }
  std::vector<double>& values() { return values_; }
  const std::vector<double>& values() const { return values_; }
  void fill(double value) { std::fill(values_.begin(), values_.end(), value); }

 private:
  std::array<int, 3> n_{0, 0, 0}, padded_{0, 0, 0};
  std::vector<double> values_;
};

// One step along an axis, as index offsets (i, j, k).
struct Offset {
  int i, j, k;
};
inline Offset unit(int axis) { return {axis == 0, axis == 1, axis == 2}; }

// A cell-centred value on the face (i, j, k) of the axis whose step is e: the mean of the face's
// two cells (the face density of eq. 2.18-2.19, rho_f).
inline double on_face(const Field& cells, const Offset& e, int i, int j, int k) {
  return 0.5 * (cells(i - e.i, j - e.j, k - e.k) + cells(i, j, k));
}

// The points of the faces normal to `axis`: one more than the cells along it.
inline std::array<int, 3> face_points(const GridShape& g, int axis) {
  std::array<int, 3> n = g.cells;
  ++n[axis];
  return n;
}

}  // namespace nvs::dem::gas
