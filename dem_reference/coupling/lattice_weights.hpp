// Volume weighting between a particle and a lattice of the gas grid (thesis section 2.4: "a linear
// (volume weighting) interpolation from the nearest eight nodes"): the trilinear weights of the
// eight nodes around a point, on the cell centres or on the faces of one axis. Weights that would
// fall on a node beyond a wall are moved to its mirror image inside (so a particle's volume is
// deposited whole), and across a periodic side they wrap round. The same weights carry a
// particle's volume and drag to the grid and the gas velocity, density and pressure gradient back,
// so what the particles are given is exactly what the gas loses.
#pragma once

#include "dem_reference/gas/gas_boundaries.hpp"
#include "dem_reference/gas/staggered_grid.hpp"

#include <array>
#include <cstddef>

namespace nvs::dem::coupling {

struct NodeWeights {
  std::array<std::size_t, 8> index{};  // into a Field of the lattice (Field::index)
  std::array<double, 8> weight{};
};

// lattice -1: cell centres; 0, 1, 2: the faces of that axis. `field` is any field on that lattice
// (for its indexing). False if the point lies outside the grid's box.
bool lattice_weights(const gas::GridShape& grid, const gas::Boundaries& sides, int lattice, const gas::Field& field,
                     const Vec3& point, NodeWeights& out);

}  // namespace nvs::dem::coupling
