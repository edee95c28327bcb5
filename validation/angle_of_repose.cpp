#include "validation/angle_of_repose.hpp"

#include "validation/bed_surface.hpp"

#include "common/error.hpp"
#include "common/statistics.hpp"
#include "dem_reference/scene_file.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

namespace nvs::validation {

namespace {

constexpr double column_width = 1e-3;  // m
constexpr double flank_low = 0.2, flank_high = 0.8;

}  // namespace

ReposeResult heap_flank_angles(const dem::Particles& p, double x_min, double x_max) {
  const std::vector<double> top = surface_heights(p, x_min, x_max, column_width);
  const std::size_t columns = top.size();
  const auto peak = static_cast<std::size_t>(std::max_element(top.begin(), top.end()) - top.begin());
  ReposeResult r;
  r.peak_height_m = top[peak];
  std::vector<double> lx, lh, rx, rh;
  for (std::size_t c = 0; c < columns; ++c) {
    const double h = top[c];
    if (h < flank_low * r.peak_height_m || h > flank_high * r.peak_height_m) continue;
    const double x = x_min + (static_cast<double>(c) + 0.5) * column_width;
    (c < peak ? lx : rx).push_back(x);
    (c < peak ? lh : rh).push_back(h);
  }
  r.left_columns = static_cast<int>(lx.size());
  r.right_columns = static_cast<int>(rx.size());
  r.left_deg = flank_angle_deg(lx, lh);
  r.right_deg = flank_angle_deg(rx, rh);
  r.angle_deg = 0.5 * (r.left_deg + r.right_deg);
  r.particles = p.size();
  return r;
}

namespace {

ReposeResult one_heap(const dem::Scene& scene, unsigned threads) {
  const auto t0 = std::chrono::steady_clock::now();
  dem::DerivedParameters d;
  auto sim = dem::build_simulation(scene, threads, &d);
  const long long steps = std::llround(scene.t_end / d.time_step);
  sim->advance(steps);
  ReposeResult r = heap_flank_angles(sim->particles(), scene.box->lower.x, scene.box->upper.x);
  const auto e = sim->energy();
  r.kinetic_energy_end = e.kinetic_translational + e.kinetic_rotational;
  r.steps = steps;
  r.max_overlap_fraction = sim->state().max_overlap_fraction;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace

ReposeEnsemble validate_repose(const std::filesystem::path& scene_file, unsigned threads, int seeds) {
  const auto t0 = std::chrono::steady_clock::now();
  const dem::Scene scene = dem::load_scene(scene_file);
  if (!scene.box) throw InputError(scene_file.string() + ": the angle of repose needs a [box] (the pile lies along x)");
  if (seeds < 1) throw InputError("--seeds = " + std::to_string(seeds) + ": must be at least 1");
  if (seeds > 1 && !scene.fill) throw InputError(scene_file.string() + ": --seeds > 1 needs a [fill] whose seed to vary");
  ReposeEnsemble e;
  std::vector<double> angles;
  for (int k = 0; k < seeds; ++k) {
    dem::Scene realisation = scene;
    if (realisation.fill) realisation.fill->seed += static_cast<std::uint64_t>(k);
    e.runs.push_back(one_heap(realisation, threads));
    if (!std::isnan(e.runs.back().angle_deg)) angles.push_back(e.runs.back().angle_deg);
  }
  const SampleSummary summary = summarize(angles);
  e.heaps = static_cast<int>(angles.size());
  e.mean_deg = angles.empty() ? std::nan("") : summary.mean;
  e.standard_error_deg = angles.size() < 2 ? std::nan("") : summary.stderr_of_mean;
  e.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

}  // namespace nvs::validation
