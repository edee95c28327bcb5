#include "coarsen2d/snapshots.hpp"

#include "common/atomic_file.hpp"
#include "common/csv_table.hpp"
#include "common/figures.hpp"
#include "common/number_format.hpp"

#include <algorithm>

namespace nvs::coarsen2d {

namespace {

constexpr int points_per_arc = 48;
constexpr int snapshot_divisors[] = {1, 2, 4, 8};

struct Snapshot {
  double t = 0.0;
  std::vector<HeapState> heaps;
};

}  // namespace

void write_snapshots(const std::vector<Cone>& initial, const ConeModel& model, const RunOptions& options,
                     const std::filesystem::path& dir) {
  const int n0 = static_cast<int>(initial.size());
  std::vector<int> targets;
  for (int divisor : snapshot_divisors) {
    const int count = std::max(1, n0 / divisor);
    if (targets.empty() || count < targets.back()) targets.push_back(count);
  }
  std::vector<Snapshot> snapshots;
  std::vector<HeapState> start;
  for (std::size_t i = 0; i < initial.size(); ++i) {
    HeapState h;
    h.id = static_cast<int>(i);
    h.cone = initial[i];
    start.push_back(h);
  }
  snapshots.push_back({0.0, start});
  RunOptions run = options;
  run.observer_evaluates = false;
  simulate_cones(initial, model, run, [&](double t, const std::vector<HeapState>& heaps) {
    if (snapshots.size() < targets.size() && static_cast<int>(heaps.size()) <= targets[snapshots.size()]) {
      snapshots.push_back({t, heaps});
    }
  });
  CsvText cells_csv({"snapshot", "t", "heap", "x", "y"}), heaps_csv({"snapshot", "t", "heap", "x", "y", "h", "vx", "vy"});
  for (std::size_t k = 0; k < snapshots.size(); ++k) {
    std::vector<Cone> cones;
    for (const HeapState& h : snapshots[k].heaps) cones.push_back(h.cone);
    const auto cells = cone_cells(cones, model, options.cells);
    const auto outlines = cell_outlines(cones, model, points_per_arc);
    for (std::size_t i = 0; i < cones.size(); ++i) {
      const HeapState& heap = snapshots[k].heaps[i];
      auto [vx, vy] = peak_velocity(cells[i], model.C);
      if (heap.on_wall_x) vx = 0.0;
      if (heap.on_wall_y) vy = 0.0;
      heaps_csv << static_cast<long long>(k) << snapshots[k].t << static_cast<long long>(heap.id) << heap.cone.x << heap.cone.y
                << heap.cone.h << vx << vy;
      heaps_csv.end_row();
    }
    // In a periodic box a cell near the edge continues on the far side: its images are drawn too,
    // image by image, so that no two polygons of one heap are adjacent in the table.
    const int reach = model.bc == BoxBoundary::periodic ? 1 : 0;
    for (int sx = -reach; sx <= reach; ++sx) {
      for (int sy = -reach; sy <= reach; ++sy) {
        for (std::size_t i = 0; i < cones.size(); ++i) {
          for (const auto& [x, y] : outlines[i]) {
            cells_csv << static_cast<long long>(k) << snapshots[k].t << static_cast<long long>(snapshots[k].heaps[i].id)
                      << x + sx * model.L << y + sy * model.L;
            cells_csv.end_row();
          }
        }
      }
    }
  }
  write_file_atomically(dir / "snapshot_cells.csv", cells_csv.text());
  write_file_atomically(dir / "snapshot_heaps.csv", heaps_csv.text());
  render_figures("coarsen2d_snapshots", dir, {{"box", format_double(model.L)}});
}

}  // namespace nvs::coarsen2d
