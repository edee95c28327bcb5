// Reading back what vtk_output.hpp writes: a run's particle series (particles.pvd: the snapshots'
// times and files) and one snapshot's ids, positions and radii (ASCII VTK PolyData as nvs writes
// it; the other arrays are not read). InputError naming the file and what is wrong otherwise.
#pragma once

#include "dem_reference/vec3.hpp"

#include <filesystem>
#include <utility>
#include <vector>

namespace nvs::dem {

struct SnapshotEntry {
  double time = 0.0;              // s
  std::filesystem::path file;     // absolute, or relative to the working directory
};
// The entries of a .pvd collection in its order, their files resolved against its folder.
std::vector<SnapshotEntry> read_pvd(const std::filesystem::path& pvd);

struct SnapshotParticles {
  std::vector<long long> id;   // the scene's particle numbers
  std::vector<Vec3> position;  // m
  std::vector<double> radius;  // m
};
SnapshotParticles read_vtp_snapshot(const std::filesystem::path& vtp);

}  // namespace nvs::dem
