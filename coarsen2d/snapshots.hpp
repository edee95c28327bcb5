// Top views of one realisation of the 2D model (thesis Fig. 4.12 e-h): the heaps' cells, apexes and
// velocities at the start and when the number of heaps first falls to N0/2, N0/4 and N0/8. Writes
// snapshot_cells.csv (snapshot,t,heap,x,y: each cell's boundary as a closed polygon, first vertex
// not repeated; in a periodic box with its eight images, which the figure clips to the box),
// snapshot_heaps.csv (snapshot,t,heap,x,y,h,vx,vy) and coarsen2d_snapshots.png/.svg.
#pragma once

#include "coarsen2d/cone_dynamics.hpp"

#include <filesystem>
#include <vector>

namespace nvs::coarsen2d {

void write_snapshots(const std::vector<Cone>& initial, const ConeModel& model, const RunOptions& options,
                     const std::filesystem::path& dir);

}  // namespace nvs::coarsen2d
