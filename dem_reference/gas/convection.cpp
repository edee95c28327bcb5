// Convection of gas momentum, -div(eps rho u u) of eq. 2.12 (thesis section 2.5.1), in flux form
// on the staggered control volume of each face. The momentum flux through a control-volume face
// is the mass flux there (the mean of the two neighbouring faces' eps rho u) times the velocity
// carried across, interpolated from the upwind side with van Leer's limiter: second order where
// the velocity is smooth, first-order upwind at extrema, so no new extrema appear (TVD). The thesis
// uses Barton's flux-limited scheme; van Leer's is the equivalent we name.
#include "dem_reference/gas/explicit_terms.hpp"

namespace nvs::dem::gas {

namespace {

// The value at the face between `centre` and `down`, seen from the upwind side: centre plus the
// van Leer-limited slope (the harmonic mean of the two one-sided slopes, zero at an extremum).
inline double van_leer(double up, double centre, double down) {
  const double behind = centre - up, ahead = down - centre;
  if (behind * ahead <= 0.0) return centre;
  return centre + behind * ahead / (behind + ahead);
}

}  // namespace

void mass_fluxes(const GasFields& f, const Field& density, std::array<Field, 3>& flux) {
  for (int d = 0; d < 3; ++d) {
    const Field& u = f.velocity[d];
    const Field& eps = f.face_porosity_old[d];
    if (flux[d].points() != u.points()) flux[d] = Field(u.points(), 0.0);
    const auto& n = u.points();
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = -ghost_layers;
      hi[a] = n[a] + ghost_layers;
    }
    lo[d] = 1 - ghost_layers;  // the face's lower cell must exist
    hi[d] = n[d] + ghost_layers - 1;  // ... and its upper cell
    const Offset e = unit(d);
    for (int k = lo[2]; k < hi[2]; ++k)
      for (int j = lo[1]; j < hi[1]; ++j)
        for (int i = lo[0]; i < hi[0]; ++i) {
          const double rho = on_face(density, e, i, j, k);
          flux[d](i, j, k) = eps(i, j, k) * rho * u(i, j, k);
        }
  }
}

void add_convection(const GridShape& g, const GasFields& f, const std::array<Field, 3>& flux, int c, Field& rate) {
  const Field& u = f.velocity[c];
  const auto& n = u.points();
  const Offset ec = unit(c);
  for (int d = 0; d < 3; ++d) {
    const Offset ed = unit(d);
    const Field& m = flux[d];
    const double inv_h = 1.0 / g.spacing_along(d);
    // The momentum flux through the control-volume face between P and P + e_d.
    auto carried = [&](int i, int j, int k) {
      const double mass = d == c ? 0.5 * (m(i, j, k) + m(i + ed.i, j + ed.j, k + ed.k))
                                 : 0.5 * (m(i + ed.i - ec.i, j + ed.j - ec.j, k + ed.k - ec.k) + m(i + ed.i, j + ed.j, k + ed.k));
      const double value = mass >= 0.0
                               ? van_leer(u(i - ed.i, j - ed.j, k - ed.k), u(i, j, k), u(i + ed.i, j + ed.j, k + ed.k))
                               : van_leer(u(i + 2 * ed.i, j + 2 * ed.j, k + 2 * ed.k), u(i + ed.i, j + ed.j, k + ed.k), u(i, j, k));
      return mass * value;
    };
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          rate(i, j, k) -= inv_h * (carried(i, j, k) - carried(i - ed.i, j - ed.j, k - ed.k));
        }
  }
}

}  // namespace nvs::dem::gas
