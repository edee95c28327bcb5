// The Faraday circulation of a shaken bed (thesis section 3.3, Fig. 3.2: two convection rolls, the
// surface layers avalanching outward from a heap's peak, the interior moving inward), from a run's
// particle snapshots, for `nvs dem circulation`. Each particle's displacement over one drive cycle
// is taken between the snapshots of consecutive cycles at the same phase (the pressed instant of
// faraday_surface.hpp; pairs whose times are not one period apart, to 1 %, are left out) and
// averaged over the last `cycles` such pairs:
//   - per bin of an x-z grid, by the particle's position at the pair's start (the arrows of Fig. 3.2);
//   - as two numbers: the mean horizontal displacement towards the nearest heap peak of the
//     interior particles (deeper than `surface_depth` below the bed's top in their column) and the
//     mean displacement away from it of the surface layer, both in m per cycle. A Faraday heap has
//     both positive; in a bed without heaps they are undefined (NaN).
// Peaks come from each pair's first snapshot (bed_surface.hpp's heaps). Particles are matched by id.
#pragma once

#include "dem_reference/vtk_input.hpp"
#include "validation/faraday_surface.hpp"

#include <vector>

namespace nvs::validation {

struct CirculationOptions {
  SurfaceOptions surface;       // the drive, the box and the heap criteria
  int cycles = 25;              // the last this many cycle pairs (thesis Fig. 3.2: 25)
  double bin = 2e-3;            // m, the x-z grid's bins
  double surface_depth = 1.5e-3;  // m, three bead diameters: the avalanching layer
};

struct CirculationBin {
  double x = 0.0, z = 0.0;    // m, the bin's centre
  double dx = 0.0, dz = 0.0;  // m per cycle, the mean displacement
  long long samples = 0;      // particle-cycles averaged
};

struct Circulation {
  std::vector<long long> cycles;   // the cycle each pair starts at
  std::vector<CirculationBin> bins;  // those with samples, in z then x order
  double inward_interior = 0.0;    // m per cycle (NaN: no heap)
  double outward_surface = 0.0;    // m per cycle (NaN: no heap)
  long long interior_samples = 0, surface_samples = 0;
};

Circulation faraday_circulation(const std::vector<dem::SnapshotEntry>& snapshots, const CirculationOptions& options);

}  // namespace nvs::validation
