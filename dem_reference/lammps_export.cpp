#include "dem_reference/lammps_export.hpp"

#include "common/error.hpp"
#include "dem_reference/checkpoint.hpp"
#include "dem_reference/vtk_output.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace nvs::dem {

namespace {

std::string g17(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

LammpsDeck lammps_deck(const Scene& scene, const std::string& data_file_name, const std::optional<std::filesystem::path>& state,
                       long long run_steps) {
  const std::string where = scene.source.empty() ? std::string("scene") : scene.source.string();
  if (scene.plate) throw InputError(where + ": the flexible plate has no LAMMPS counterpart; export-lammps handles walls and boxes");
  DerivedParameters d;
  auto sim = build_simulation(scene, 1, &d);
  if (state) restore_checkpoint(*state, *sim);
  const Particles& p = sim->particles();
  const double m_mean = scene.material.density * std::numbers::pi / 6.0 * std::pow(d.mean_diameter, 3);
  const ContactMaterial& c = d.contact;
  const RestitutionDamping damping = RestitutionDamping::from(c);
  const double k_t = tangential_stiffness(c);
  // gamma = eta / m_eff for the pair of mean particles and for a mean particle on a wall.
  const double pair_meff = 0.5 * m_mean, wall_meff = m_mean;
  auto gamma = [](double factor, double meff) { return factor * std::sqrt(meff) / meff; };
  const std::string pair_args = g17(c.k_n) + " " + g17(k_t) + " " + g17(gamma(damping.normal_factor, pair_meff)) + " " +
                                g17(gamma(damping.tangential_factor, pair_meff)) + " " + g17(c.mu) + " 1";
  const std::string wall_args = g17(c.k_n) + " " + g17(k_t) + " " + g17(gamma(damping.normal_factor, wall_meff)) + " " +
                                g17(gamma(damping.tangential_factor, wall_meff)) + " " + g17(c.mu) + " 1";

  // Domain: the box, or the particles' extent padded.
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = {std::min(lo.x, p.x[i] - p.radius[i]), std::min(lo.y, p.y[i] - p.radius[i]), std::min(lo.z, p.z[i] - p.radius[i])};
    hi = {std::max(hi.x, p.x[i] + p.radius[i]), std::max(hi.y, p.y[i] + p.radius[i]), std::max(hi.z, p.z[i] + p.radius[i])};
  }
  const double pad = 10.0 * d.mean_diameter;
  if (scene.box) {
    lo = scene.box->lower;
    hi = scene.box->upper;
    if (scene.box->open_top) hi.z = std::max(hi.z, lo.z + 4.0 * (hi.z - lo.z));
    const double a = norm(scene.box->motion.amplitude);
    if (!scene.box->box_frame) {
      lo.z -= a;
      hi.z += a;
    }
  } else {
    lo = lo - Vec3{pad, pad, pad};
    hi = hi + Vec3{pad, pad, pad};
  }
  std::ostringstream data;
  data.precision(17);
  data << "LAMMPS data file written by nvs dem export-lammps from " << where << "\n\n"
       << p.size() << " atoms\n1 atom types\n\n"
       << lo.x << " " << hi.x << " xlo xhi\n" << lo.y << " " << hi.y << " ylo yhi\n" << lo.z << " " << hi.z << " zlo zhi\n\n"
       << "Atoms # sphere\n\n";
  const auto order = id_order(p);
  for (const auto i : order) {
    data << p.id[i] + 1 << " 1 " << 2.0 * p.radius[i] << " " << scene.material.density << " " << p.x[i] << " " << p.y[i]
         << " " << p.z[i] << "\n";
  }
  data << "\nVelocities\n\n";
  for (const auto i : order) {
    data << p.id[i] + 1 << " " << p.vx[i] << " " << p.vy[i] << " " << p.vz[i] << " " << p.wx[i] << " " << p.wy[i] << " " << p.wz[i] << "\n";
  }

  const long long steps = run_steps >= 0 ? run_steps : std::llround((scene.t_end - sim->time()) / d.time_step);
  std::ostringstream in;
  in.precision(17);
  in << "# LAMMPS input deck written by nvs dem export-lammps from " << where << " (" << scene.name << ")\n"
     << "# contact: k_n = " << c.k_n << " N/m, k_t = " << k_t << " N/m, e_n = " << c.e_n << ", e_t = " << c.e_t
     << ", mu = " << c.mu << "; time step " << d.time_step << " s = contact time / " << d.contact_time / d.time_step << "\n"
     << "units si\natom_style sphere\nboundary f f f\ncomm_modify vel yes\n"
     << "read_data " << data_file_name << "\n"
     << "pair_style gran/hooke/history " << pair_args << "\npair_coeff * *\n"
     << "neighbor " << d.skin << " bin\nneigh_modify delay 0 every 1 check yes\n"
     << "timestep " << d.time_step << "\nfix integrate all nve/sphere\n";
  const double g = norm(scene.gravity);
  const Vec3 gdir = g > 0 ? (1.0 / g) * scene.gravity : Vec3{0, 0, -1};
  if (scene.box && scene.box->box_frame && norm(scene.box->motion.amplitude) > 0.0) {
    const auto& m = scene.box->motion;
    if (m.amplitude.x != 0.0 || m.amplitude.y != 0.0) throw InputError(where + ": export-lammps handles box motion along z only");
    // Box frame: g_eff = g - a_box = -(g - A omega^2 sin(omega t + phase)) e_z.
    in << "variable geff equal " << g << "-(" << m.amplitude.z * m.omega * m.omega << ")*sin(" << m.omega << "*(time+" << sim->time() << ")+" << m.phase << ")\n"
       << "fix gravity all gravity v_geff vector 0 0 -1\n";
  } else if (g > 0) {
    in << "fix gravity all gravity " << g << " vector " << gdir.x << " " << gdir.y << " " << gdir.z << "\n";
  }
  int wall = 0;
  if (scene.box) {
    const auto& b = *scene.box;
    const bool wiggle = !b.box_frame && norm(b.motion.amplitude) > 0.0;
    in << "fix wall" << ++wall << " all wall/gran hooke/history " << wall_args << " xplane " << b.lower.x << " " << b.upper.x << "\n";
    in << "fix wall" << ++wall << " all wall/gran hooke/history " << wall_args << " yplane " << b.lower.y << " " << b.upper.y << "\n";
    in << "fix wall" << ++wall << " all wall/gran hooke/history " << wall_args << " zplane " << b.lower.z << " "
       << (b.open_top ? std::string("NULL") : g17(b.upper.z));
    if (wiggle) in << " wiggle z " << b.motion.amplitude.z << " " << 2.0 * std::numbers::pi / b.motion.omega;
    in << "\n";
  }
  for (const auto& pl : scene.planes) {
    const Vec3 n = (1.0 / norm(pl.normal)) * pl.normal;
    const char* axis = std::abs(n.x) == 1.0 ? "xplane" : std::abs(n.y) == 1.0 ? "yplane" : std::abs(n.z) == 1.0 ? "zplane" : nullptr;
    if (!axis) throw InputError(where + ": export-lammps handles axis-aligned planes only");
    const double at = std::abs(n.x) == 1.0 ? pl.point.x : std::abs(n.y) == 1.0 ? pl.point.y : pl.point.z;
    const bool lower = n.x + n.y + n.z > 0.0;
    in << "fix wall" << ++wall << " all wall/gran hooke/history " << wall_args << " " << axis << " "
       << (lower ? g17(at) : std::string("NULL")) << " " << (lower ? std::string("NULL") : g17(at)) << "\n";
  }
  // ke is the translational kinetic energy only; erotate/sphere adds the rotational part, which nvs
  // reports beside it (energies.csv, energy_end), so the two runs can be compared term by term.
  in << "compute erot all erotate/sphere\nthermo_style custom step atoms ke c_erot\n"
     << "thermo " << std::max(1LL, steps / 10) << "\nrun " << steps << "\n";

  std::ostringstream notes;
  notes << "export-lammps: damping gamma = eta / m_eff for two mean particles (pairs) and one (walls); exact for equal sizes\n";
  if (scene.box && !scene.box->box_frame && norm(scene.box->motion.amplitude) > 0.0) {
    notes << "export-lammps: LAMMPS wiggles only the floor; the side walls stand still (nvs moves them tangentially)\n";
  }
  return {in.str(), data.str(), notes.str()};
}

}  // namespace nvs::dem
