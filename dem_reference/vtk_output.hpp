// ParaView-readable particle snapshots: one VTK XML PolyData file (.vtp) per snapshot with the
// particles as points (in id order) carrying id, radius, velocity and angular velocity, and a .pvd
// collection listing them by time. Both are written atomically; the collection is rewritten after
// each snapshot, so an interrupted run leaves a readable series.
#pragma once

#include "dem_reference/particles.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace nvs::dem {

void write_vtp_snapshot(const std::filesystem::path& path, const Particles& particles);

class PvdCollection {
 public:
  explicit PvdCollection(std::filesystem::path path) : path_(std::move(path)) {}
  // A collection that goes on from the one already at `path` (a run continued in its own folder):
  // its snapshots before time `before` are kept, the rest are dropped.
  static PvdCollection continuing(const std::filesystem::path& path, double before);
  // Records a snapshot (file name relative to the collection's folder) and rewrites the collection.
  void add(double time, const std::string& file);

 private:
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> entries_;
};

// The particle order sorted by id (the scene's order), for output.
std::vector<std::size_t> id_order(const Particles& particles);

}  // namespace nvs::dem
