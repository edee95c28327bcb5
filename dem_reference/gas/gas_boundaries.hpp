// Boundary conditions of the gas on the six sides of its box (thesis section 2.5; the issue's
// list): no-slip and free-slip walls, periodic pairs of sides, a prescribed inflow velocity, and a
// prescribed pressure (an open side). Each is imposed through the ghost values around the domain
// and, for the velocity normal to a side, through which faces carry a momentum equation:
//   wall, inflow: the boundary face's normal velocity is prescribed (0, or the inflow's);
//   pressure:     the boundary face is solved like an interior one, against the side's pressure
//                 half a cell away; tangential velocities and the porosity have zero gradient;
//   periodic:     the last face is the first; ghosts are copies from the other side.
// A no-slip side mirrors the tangential velocity with its sign changed (zero on the side), a
// free-slip or pressure side without (zero shear).
#pragma once

#include "dem_reference/gas/staggered_grid.hpp"
#include "dem_reference/vec3.hpp"

#include <array>
#include <string>

namespace nvs::dem::gas {

enum class SideKind { no_slip, free_slip, periodic, inflow, pressure };

struct Side {
  SideKind kind = SideKind::no_slip;
  Vec3 velocity;          // inflow: the gas velocity through the side (m/s, superficial = interstitial there)
  double pressure = 0.0;  // pressure side: Pa
};

// Sides in the order x-, x+, y-, y+, z-, z+ (side 2 a + s is axis a, s = 0 low and 1 high).
using Boundaries = std::array<Side, 6>;

inline const Side& side(const Boundaries& b, int axis, int high) { return b[2 * axis + high]; }
std::string side_name(int axis, int high);  // "x-", ..., "z+"
// InputError naming the side when a periodic side faces a non-periodic one.
void check_boundaries(const Boundaries& b);

// Ghost values of a cell-centred scalar: zero gradient at walls and open sides, copies across
// periodic ones.
void fill_scalar_ghosts(Field& f, const Boundaries& b);
// Ghost values of the pressure (held as p - reference): as fill_scalar_ghosts, but a pressure
// side's ghost cells hold its pressure (so the side's pressure sits half a cell outside it).
void fill_pressure_ghosts(Field& p, const Boundaries& b, double reference);
// Ghost values of the `component` velocity (on its own faces), with the boundary faces' prescribed
// normal velocities set first where the side prescribes one.
void fill_velocity_ghosts(Field& u, int component, const Boundaries& b);
// Ghost values of a face-centred scalar (porosity on the faces of `axis`): zero gradient, or copies
// across periodic sides.
void fill_face_scalar_ghosts(Field& f, int axis, const Boundaries& b);

}  // namespace nvs::dem::gas
