// Which cones can share a cell boundary: the Apollonius graph (the dual of the additively weighted
// Voronoi diagram) of the apexes with weights w_i = h_i / tan(alpha), built by CGAL's
// Apollonius_graph_2 with exact predicates (docs/design.md section 5.1). Cone i is highest at p
// exactly when |p - c_i| - w_i < |p - c_j| - w_j for all j, so its cell is its Apollonius cell; a
// site inside another's disk (a cone entirely under another) is hidden and has no cell.
#pragma once

#include <vector>

namespace nvs::coarsen2d {

struct WeightedSite {
  double x = 0.0, y = 0.0, weight = 0.0;
};

struct NeighbourGraph {
  std::vector<std::vector<int>> neighbours;  // per site, the visible sites adjacent to it (no repeats)
  std::vector<bool> hidden;
};

NeighbourGraph apollonius_neighbours(const std::vector<WeightedSite>& sites);

}  // namespace nvs::coarsen2d
