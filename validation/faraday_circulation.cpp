// The Faraday circulation from a run's snapshots (faraday_circulation.hpp).
#include "validation/faraday_circulation.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

namespace nvs::validation {

namespace {

// A pair of snapshots counts as one cycle apart when their times differ from the period by at most this share of it.
constexpr double period_tolerance = 0.01;

struct Sums {
  double dx = 0.0, dz = 0.0;
  long long samples = 0;
};

std::vector<double> heights_of(const dem::SnapshotParticles& p, const SurfaceOptions& o) {
  std::vector<double> x(p.position.size()), z(p.position.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = p.position[i].x;
    z[i] = p.position[i].z;
  }
  return surface_heights(x.size(), x.data(), z.data(), p.radius.data(), o.x_min, o.x_max, o.column_width);
}

}  // namespace

Circulation faraday_circulation(const std::vector<dem::SnapshotEntry>& snapshots, const CirculationOptions& o) {
  if (o.cycles < 1) throw InputError("circulation: cycles = " + std::to_string(o.cycles) + ": must be at least 1");
  if (!(o.bin > 0.0)) throw InputError("circulation: bin = " + format_double(o.bin) + " m: must be positive");
  if (!(o.surface_depth > 0.0)) throw InputError("circulation: surface depth = " + format_double(o.surface_depth) + " m: must be positive");
  const double period = 1.0 / o.surface.frequency;
  const auto picks = pressed_snapshots(snapshots, o.surface.frequency, o.surface.phase);
  std::vector<std::size_t> starts;  // into picks: pairs (k, k + 1) one cycle apart
  for (std::size_t k = 0; k + 1 < picks.size(); ++k) {
    const double apart = picks[k + 1].snapshot->time - picks[k].snapshot->time;
    if (picks[k + 1].cycle == picks[k].cycle + 1 && std::abs(apart - period) <= period_tolerance * period) starts.push_back(k);
  }
  if (starts.empty()) {
    throw InputError("circulation: no two snapshots one period apart at the pressed phase (" + std::to_string(picks.size()) +
                     " cycles have a snapshot near it)");
  }
  if (starts.size() > static_cast<std::size_t>(o.cycles)) starts.erase(starts.begin(), starts.end() - o.cycles);

  Circulation out;
  std::map<std::pair<long long, long long>, Sums> bins;  // by (z, x) bin index
  double inward = 0.0, outward = 0.0;
  std::vector<long long> at;  // particle id -> its place in the pair's second snapshot
  for (std::size_t k : starts) {
    out.cycles.push_back(picks[k].cycle);
    const dem::SnapshotParticles a = dem::read_vtp_snapshot(picks[k].snapshot->file);
    const dem::SnapshotParticles b = dem::read_vtp_snapshot(picks[k + 1].snapshot->file);
    const long long largest = b.id.empty() ? -1 : *std::max_element(b.id.begin(), b.id.end());
    at.assign(static_cast<std::size_t>(largest + 1), -1);
    for (std::size_t i = 0; i < b.id.size(); ++i) at[static_cast<std::size_t>(b.id[i])] = static_cast<long long>(i);
    const std::vector<double> top = heights_of(a, o.surface);
    const BedSurface surface = find_heaps(top, o.surface.x_min, o.surface.column_width, o.surface.criteria);
    for (std::size_t i = 0; i < a.id.size(); ++i) {
      const long long id = a.id[i];
      if (id > largest || at[static_cast<std::size_t>(id)] < 0) continue;  // left the run between the two
      const dem::Vec3& from = a.position[i];
      const dem::Vec3& to = b.position[static_cast<std::size_t>(at[static_cast<std::size_t>(id)])];
      const double dx = to.x - from.x, dz = to.z - from.z;
      Sums& s = bins[{static_cast<long long>(std::floor(from.z / o.bin)), static_cast<long long>(std::floor(from.x / o.bin))}];
      s.dx += dx;
      s.dz += dz;
      ++s.samples;
      if (surface.heaps.empty()) continue;
      double peak = surface.heaps.front().peak_x;
      for (const Heap& h : surface.heaps) {
        if (std::abs(h.peak_x - from.x) < std::abs(peak - from.x)) peak = h.peak_x;
      }
      const double towards_peak = peak > from.x ? dx : peak < from.x ? -dx : 0.0;
      const auto column = std::clamp<long long>(static_cast<long long>(std::floor((from.x - o.surface.x_min) / o.surface.column_width)), 0,
                                                static_cast<long long>(top.size()) - 1);
      if (top[static_cast<std::size_t>(column)] - from.z > o.surface_depth) {
        inward += towards_peak;
        ++out.interior_samples;
      } else {
        outward -= towards_peak;
        ++out.surface_samples;
      }
    }
  }
  for (const auto& [where, s] : bins) {
    const double n = static_cast<double>(s.samples);
    out.bins.push_back({(static_cast<double>(where.second) + 0.5) * o.bin, (static_cast<double>(where.first) + 0.5) * o.bin, s.dx / n, s.dz / n,
                        s.samples});
  }
  out.inward_interior = out.interior_samples > 0 ? inward / static_cast<double>(out.interior_samples) : std::nan("");
  out.outward_surface = out.surface_samples > 0 ? outward / static_cast<double>(out.surface_samples) : std::nan("");
  return out;
}

}  // namespace nvs::validation
