// The explicit part A^n of the gas momentum equation (thesis eq. 2.17): convection and viscous
// stress at the old time level, on the faces of one velocity component's staggered control
// volumes. Both are written as differences of fluxes through the control volumes' faces, so they
// move momentum between faces and create none (periodic box: the total is conserved to rounding).
#pragma once

#include "dem_reference/gas/gas_solver.hpp"

namespace nvs::dem::gas {

// eps_f rho_f u on the faces of each axis, rho_f the mean of the two cells; computed from the
// first ghost face to the last face beyond the domain (what add_convection reads).
void mass_fluxes(const GasFields& f, const Field& density, std::array<Field, 3>& flux);

// rate(P) -= div(m u_c) at each face of component c, with the transported velocity at the control
// volumes' faces interpolated by van Leer's limiter from the upwind side.
void add_convection(const GridShape& g, const GasFields& f, const std::array<Field, 3>& flux, int c, Field& rate);

// rate(P) += div(eps sigma)_c at each face of component c (central differences; eps at the old
// time level, averaged to the control volume's faces and edges).
void add_viscous_stress(const GridShape& g, const GasFields& f, double viscosity, int c, Field& rate);

}  // namespace nvs::dem::gas
