// Initial states of the 2D model (thesis section 4.8; docs/design.md section 5.5), drawn from
// realisation k's own stream of the seed (common/random_streams), so any realisation is reproducible
// alone:
//   grid:   n x n heaps (N0 = n^2, a perfect square), the thesis's perturbed grid: along each row the
//           gaps between apexes (and to the walls, halved) are uniform in (0.5, 1.5) L/n, rescaled to
//           fill the box; likewise along each column for y;
//   random: N0 apexes uniform in the box, at least 0.35 L/sqrt(N0) apart (so that no cone starts
//           hidden under a neighbour).
// Heights: h0 + uniform(-0.05, 0.05) L/sqrt(N0), with the base h0 = 2 tan(alpha) L/sqrt(N0), so every
// cone reaches twice the mean spacing and no cell starts on the bare floor. (The cells do not depend
// on h0; the material does, through the floor.)
#pragma once

#include "coarsen2d/cone_landscape.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace nvs::coarsen2d {

enum class Layout { grid, random };

Layout parse_layout(std::string_view text, std::string_view option);
std::string to_string(Layout layout);

// InputError if N0 < 1, or not a perfect square for the grid.
std::vector<Cone> initial_cones(int heaps, Layout layout, std::uint64_t seed, std::uint64_t realisation,
                                const ConeModel& model);

}  // namespace nvs::coarsen2d
