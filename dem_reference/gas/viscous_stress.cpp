// The viscous force div(eps sigma) of eq. 2.12 (eq. 2.12's -div(eps tau), tau being the momentum
// flux -sigma), sigma = mu (grad u + grad u^T) - (2/3) mu (div u) I, by central differences on
// each face's staggered control volume: the normal stress at the cell centres on either side,
// the shear stresses on the edges between them. Walls enter through the ghost velocities
// (gas_boundaries: mirrored with the sign changed for no-slip, so the wall's shear is the
// one-sided difference over half a cell).
#include "dem_reference/gas/explicit_terms.hpp"

namespace nvs::dem::gas {

void add_viscous_stress(const GridShape& g, const GasFields& f, double mu, int c, Field& rate) {
  const Field& uc = f.velocity[c];
  const Field& eps = f.porosity_old;
  const auto& n = uc.points();
  const Offset ec = unit(c);
  const double inv_hc = 1.0 / g.spacing_along(c);
  // div u of cell (i, j, k)
  auto divergence = [&](int i, int j, int k) {
    double sum = 0.0;
    for (int b = 0; b < 3; ++b) {
      const Offset eb = unit(b);
      sum += (f.velocity[b](i + eb.i, j + eb.j, k + eb.k) - f.velocity[b](i, j, k)) / g.spacing_along(b);
    }
    return sum;
  };
  for (int d = 0; d < 3; ++d) {
    const Offset ed = unit(d);
    const double inv_hd = 1.0 / g.spacing_along(d);
    const Field& ud = f.velocity[d];
    // eps sigma_cd on the control-volume face between P and P + e_d.
    auto stress = [&](int i, int j, int k) {
      if (d == c) {
        const double normal = 2.0 * mu * (uc(i + ec.i, j + ec.j, k + ec.k) - uc(i, j, k)) * inv_hc -
                              (2.0 / 3.0) * mu * divergence(i, j, k);
        return eps(i, j, k) * normal;
      }
      const double shear = mu * ((uc(i + ed.i, j + ed.j, k + ed.k) - uc(i, j, k)) * inv_hd +
                                 (ud(i + ed.i, j + ed.j, k + ed.k) - ud(i + ed.i - ec.i, j + ed.j - ec.j, k + ed.k - ec.k)) * inv_hc);
      const double edge_eps = 0.25 * (eps(i, j, k) + eps(i - ec.i, j - ec.j, k - ec.k) + eps(i + ed.i, j + ed.j, k + ed.k) +
                                      eps(i + ed.i - ec.i, j + ed.j - ec.j, k + ed.k - ec.k));
      return edge_eps * shear;
    };
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          rate(i, j, k) += inv_hd * (stress(i, j, k) - stress(i - ed.i, j - ed.j, k - ed.k));
        }
  }
}

}  // namespace nvs::dem::gas
