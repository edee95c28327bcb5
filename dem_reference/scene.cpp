#include "dem_reference/scene.hpp"

#include "dem_reference/scene_gas.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"
#include "common/random_streams.hpp"
#include "plate_mechanics/materials.hpp"
#include "plate_mechanics/plate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace nvs::dem {

namespace {

// Self-weight bending keeps the Navier terms above this fraction of the first (slopes to ~1e-6).
constexpr double bending_relative_cutoff = 1e-6;
// Finer steps than this per contact resolve nothing more, and a run of them would not end
// (steps_per_contact = 1e18 gave 10^17 steps for 20 microseconds).
constexpr double max_steps_per_contact = 1e6;

std::string where(const Scene& s) { return s.source.empty() ? std::string("scene") : s.source.string(); }

std::string vec_text(const Vec3& v) {
  std::string text = "(";
  text += format_double(v.x);
  text += ", ";
  text += format_double(v.y);
  text += ", ";
  text += format_double(v.z);
  text += ")";
  return text;
}

// Inside, or touching a face with an overlap below `r` times the admissible overlap fraction (a
// bead resting on the floor overlaps it by m g / k_n).
bool inside_box(const BoxSpec& box, const Vec3& p, double r) {
  return p.x - r >= box.lower.x && p.x + r <= box.upper.x && p.y - r >= box.lower.y && p.y + r <= box.upper.y &&
         p.z - r >= box.lower.z && (box.open_top || p.z + r <= box.upper.z);
}

double sphere_mass(double density, double d) { return density * std::numbers::pi / 6.0 * d * d * d; }

}  // namespace

Particles place_particles(const Scene& s) {
  Particles p;
  for (std::size_t k = 0; k < s.particles.size(); ++k) {
    const ParticleSpec& spec = s.particles[k];
    if (s.box && !inside_box(*s.box, spec.position, 0.5 * spec.diameter * (1.0 - 2.0 * s.overlap_limit))) {
      throw InputError(where(s) + ": particle " + std::to_string(k) + " at " + vec_text(spec.position) +
                       " with diameter " + format_double(spec.diameter) + " lies outside the box " +
                       vec_text(s.box->lower) + ".." + vec_text(s.box->upper));
    }
    p.add(spec.position, spec.velocity, spec.angular_velocity, 0.5 * spec.diameter, s.material.density);
  }
  if (s.fill) {
    const FillSpec& f = *s.fill;
    // Sites that fit, forgiving the rounding of a region given as a whole number of spacings.
    constexpr double rounding = 1e-9;
    // Held at count, which fills a whole axis, before the conversion (a region of 1e308 m holds more
    // sites than any integer).
    const auto sites = [&](double lo, double hi, double step) {
      const double n = std::floor((hi - lo) / step + rounding);
      return n < static_cast<double>(f.count) ? static_cast<std::size_t>(n) : f.count;
    };
    // Coordinates so large that one spacing is lost to their rounding put beads on top of each other.
    constexpr double spacing_resolution = 1e-6;
    const auto require_resolved = [&](double lo, double hi, double step, const char* axis) {
      if (std::abs(((lo + step) - lo) - step) > spacing_resolution * step ||
          std::abs((hi - (hi - step)) - step) > spacing_resolution * step) {
        throw InputError(where(s) + ": [fill] region " + vec_text(f.lower) + ".." + vec_text(f.upper) + ": its " + axis +
                         " coordinates are too large to resolve the site spacing " + format_double(step));
      }
    };
    const auto require_sites = [&](const Vec3& a) {
      require_resolved(f.lower.x, f.upper.x, a.x, "x");
      require_resolved(f.lower.y, f.upper.y, a.y, "y");
      require_resolved(f.lower.z, f.upper.z, a.z, "z");
      const std::size_t nx = sites(f.lower.x, f.upper.x, a.x), ny = sites(f.lower.y, f.upper.y, a.y),
                        nz = sites(f.lower.z, f.upper.z, a.z);
      if (static_cast<double>(nx) * static_cast<double>(ny) * static_cast<double>(nz) < static_cast<double>(f.count)) {
        throw InputError(where(s) + ": [fill] region " + vec_text(f.lower) + ".." + vec_text(f.upper) + " holds " +
                         std::to_string(nx * ny * nz) + " lattice sites of spacing " + vec_text(a) + ", not count = " +
                         std::to_string(f.count));
      }
    };
    // The spacing and the smallest diameter the clipped spread allows bound the sites from above:
    // a count beyond them is refused before its diameters are drawn (2^32 would not fit in memory).
    const double least_diameter = f.diameter - f.clip_sigma * f.diameter_sd;
    const Vec3 least{std::max(f.spacing.x, least_diameter), std::max(f.spacing.y, least_diameter), std::max(f.spacing.z, least_diameter)};
    if (least.x > 0.0 && least.y > 0.0 && least.z > 0.0) require_sites(least);
    auto stream = realisation_stream(f.seed, 0);
    const auto diameters = polydisperse_diameters(f.count, f.diameter, f.diameter_sd, f.clip_sigma, stream);
    const double d_max = *std::max_element(diameters.begin(), diameters.end());
    const Vec3 a{std::max(f.spacing.x, d_max), std::max(f.spacing.y, d_max), std::max(f.spacing.z, d_max)};
    require_sites(a);
    const std::size_t nx = sites(f.lower.x, f.upper.x, a.x), ny = sites(f.lower.y, f.upper.y, a.y);
    for (std::size_t k = 0; k < f.count; ++k) {
      const std::size_t ix = k % nx, iy = (k / nx) % ny, iz = k / (nx * ny);
      auto jitter = [&](double step) { return 0.5 * (step - diameters[k]) * f.jitter * (2.0 * uniform_open01(stream) - 1.0); };
      const double jx = jitter(a.x), jy = jitter(a.y), jz = jitter(a.z);
      const Vec3 pos{f.lower.x + (static_cast<double>(ix) + 0.5) * a.x + jx, f.lower.y + (static_cast<double>(iy) + 0.5) * a.y + jy,
                     f.lower.z + (static_cast<double>(iz) + 0.5) * a.z + jz};
      const double vx = f.velocity_sd * standard_normal(stream), vy = f.velocity_sd * standard_normal(stream),
                   vz = f.velocity_sd * standard_normal(stream);
      if (!std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(vz)) {
        throw InputError(where(s) + ": [fill] velocity_sd = " + format_double(f.velocity_sd) +
                         " draws a velocity that is not finite for particle " + std::to_string(k));
      }
      if (s.box && !inside_box(*s.box, pos, 0.5 * diameters[k])) {
        throw InputError(where(s) + ": [fill] places particle " + std::to_string(k) + " at " + vec_text(pos) +
                         " outside the box " + vec_text(s.box->lower) + ".." + vec_text(s.box->upper));
      }
      p.add(pos, {vx, vy, vz}, {}, 0.5 * diameters[k], s.material.density);
    }
  }
  return p;
}

DerivedParameters derive_parameters(const Scene& s, const Particles& p) {
  DerivedParameters d;
  double sum_d = 0.0, r_min = p.radius[0], r_max = p.radius[0];
  for (const double r : p.radius) {
    sum_d += 2.0 * r;
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
  }
  d.mean_diameter = sum_d / static_cast<double>(p.size());
  const double m_min = sphere_mass(s.material.density, 2.0 * r_min), m_max = sphere_mass(s.material.density, 2.0 * r_max);
  d.contact = {s.material.e_n, s.material.e_t, s.material.mu, 0.0};
  d.contact.k_n = s.material.k_n ? *s.material.k_n
                                 : stiffness_for_overlap(m_max, s.material.impact_speed,
                                                         s.material.max_overlap_fraction * d.mean_diameter);
  validate_contact_material(d.contact, where(s) + ": ");
  // The shortest contact is between the two lightest particles (or the lightest and a wall).
  const double m_eff = (s.particle_contacts && p.size() > 1) ? 0.5 * m_min : m_min;
  d.contact_time = contact_time(d.contact, m_eff);
  d.stable_time_step = stable_time_step(d.contact, m_eff);
  d.time_step = s.time_step ? *s.time_step : d.contact_time / s.steps_per_contact;
  if (d.time_step > d.stable_time_step) {
    throw InputError(where(s) + ": time step " + format_double(d.time_step) + " s exceeds the stable limit " +
                     format_double(d.stable_time_step) + " s (2 / omega of the stiffest contact, k_n = " +
                     format_double(d.contact.k_n) + " N/m)");
  }
  if (d.time_step < d.contact_time / max_steps_per_contact) {
    throw InputError(where(s) + ": time step " + format_double(d.time_step) + " s divides the contact time " +
                     format_double(d.contact_time) + " s into more than 1e6 steps (steps_per_contact or time_step)");
  }
  d.skin = s.skin_fraction * d.mean_diameter;
  return d;
}

std::unique_ptr<Simulation> build_simulation(const Scene& s, unsigned threads, DerivedParameters* derived) {
  Particles particles = place_particles(s);
  const DerivedParameters d = derive_parameters(s, particles);
  if (derived) *derived = d;

  std::vector<PlaneWall> walls;
  for (const PlaneSpec& spec : s.planes) walls.push_back({spec.point, (1.0 / norm(spec.normal)) * spec.normal, spec.motion, "plane"});
  EngineSettings settings;
  settings.time_step = d.time_step;
  settings.gravity = s.gravity;
  settings.particle_contacts = s.particle_contacts;
  settings.skin = d.skin;
  settings.adaptive_skin = s.adaptive_skin;
  settings.threads = threads;
  if (s.box) {
    for (auto& w : box_walls(s.box->lower, s.box->upper, s.box->open_top, s.box->motion)) walls.push_back(w);
    if (s.box->box_frame) {
      for (const PlaneSpec& spec : s.planes) {
        if (norm(spec.motion.amplitude) > 0.0) {
          throw InputError(where(s) + ": [box] frame = \"box\" needs every [[plane]] to be fixed to the box (no amplitude)");
        }
      }
      settings.frame_motion = s.box->motion;
    }
  }
  std::optional<FlexiblePlate> plate;
  if (s.plate) {
    const PlateSpec& ps = *s.plate;
    const double g = norm(s.gravity);
    const double omega = 2.0 * std::numbers::pi * ps.frequency;
    plate = FlexiblePlate{ps.Lx, ps.Ly, ps.k, ps.l, ps.gamma * g / (omega * omega), omega, ps.phase, ps.z0, {}};
    if (ps.self_weight) {
      const auto m = plate::material_or_error(ps.material, where(s) + ": plate.material");
      plate::Plate body{ps.Lx, ps.Ly, ps.thickness, m.E, m.nu, m.rho, 0.0, plate::PlateKind::plate};
      plate->bending = self_weight_bending(body, g, bending_relative_cutoff);
    }
  }
  auto simulation = std::make_unique<Simulation>(std::move(particles), std::move(walls), std::move(plate), d.contact, settings);
  if (s.gas) simulation->set_force_field(build_gas_coupling(s, d.time_step));
  return simulation;
}

}  // namespace nvs::dem
