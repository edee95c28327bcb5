// A shaken bed's surface cycle by cycle and its tracked heap peaks (faraday_surface.hpp).
#include "validation/faraday_surface.hpp"

#include "common/error.hpp"

#include <cmath>
#include <map>
#include <numbers>

namespace nvs::validation {

namespace {
// A cycle is taken only from a snapshot within this fraction of a period of its pressed instant.
constexpr double farthest_turns = 0.125;
}  // namespace

std::vector<CycleSnapshot> pressed_snapshots(const std::vector<dem::SnapshotEntry>& snapshots, double frequency, double phase) {
  if (!(frequency > 0.0)) throw InputError("bed surface: the drive frequency " + std::to_string(frequency) + " Hz must be positive");
  constexpr double pressed = 1.5 * std::numbers::pi;
  const double omega = 2.0 * std::numbers::pi * frequency;
  std::map<long long, std::pair<double, const dem::SnapshotEntry*>> nearest;
  for (const auto& s : snapshots) {
    const double turns = (omega * s.time + phase - pressed) / (2.0 * std::numbers::pi);
    const auto cycle = std::llround(turns);
    const double off = std::abs(turns - static_cast<double>(cycle));
    if (off > farthest_turns) continue;
    auto [it, fresh] = nearest.try_emplace(cycle, off, &s);
    if (!fresh && off < it->second.first) it->second = {off, &s};
  }
  std::vector<CycleSnapshot> out;
  for (const auto& [cycle, pick] : nearest) out.push_back({cycle, pick.second});
  return out;
}

std::vector<CycleSurface> surface_by_cycle(const std::vector<dem::SnapshotEntry>& snapshots, const SurfaceOptions& o) {
  std::vector<CycleSurface> out;
  for (const auto& [cycle, snapshot] : pressed_snapshots(snapshots, o.frequency, o.phase)) {
    const dem::SnapshotParticles p = dem::read_vtp_snapshot(snapshot->file);
    std::vector<double> x(p.position.size()), z(p.position.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = p.position[i].x;
      z[i] = p.position[i].z;
    }
    CycleSurface c;
    c.cycle = cycle;
    c.time = snapshot->time;
    c.top = surface_heights(x.size(), x.data(), z.data(), p.radius.data(), o.x_min, o.x_max, o.column_width);
    c.surface = find_heaps(c.top, o.x_min, o.column_width, o.criteria);
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<TrackedPeak> track_peaks(const std::vector<CycleSurface>& cycles, double link_distance) {
  std::vector<TrackedPeak> peaks;
  std::vector<std::pair<double, int>> before;  // the last cycle's peaks: x and heap
  int next_heap = 0;
  for (const auto& c : cycles) {
    std::vector<std::pair<double, int>> now;
    std::vector<bool> continued(before.size(), false);
    for (const Heap& h : c.surface.heaps) {
      int heap = -1;
      double best = link_distance;
      std::size_t best_k = 0;
      for (std::size_t k = 0; k < before.size(); ++k) {
        const double d = std::abs(before[k].first - h.peak_x);
        if (!continued[k] && d <= best) {
          best = d;
          best_k = k;
          heap = before[k].second;
        }
      }
      if (heap >= 0) {
        continued[best_k] = true;
      } else {
        heap = next_heap++;
      }
      now.emplace_back(h.peak_x, heap);
      peaks.push_back({c.time, heap, h.peak_x, h.peak_height});
    }
    before = std::move(now);
  }
  return peaks;
}

}  // namespace nvs::validation
