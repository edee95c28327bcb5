// Flat walls: an infinite plane through `point` with unit `normal` pointing into the region the
// particles occupy, moving rigidly by a prescribed sinusoidal motion. A closed (or open-topped)
// box is its six (five) faces. A particle of radius R at distance d from the plane overlaps it by
// R - d; the wall's velocity enters the contact's relative velocity.
#pragma once

#include "dem_reference/boundary_motion.hpp"
#include "dem_reference/vec3.hpp"

#include <string>
#include <vector>

namespace nvs::dem {

struct PlaneWall {
  Vec3 point;
  Vec3 normal;  // unit, into the particles' region
  SinusoidalMotion motion;
  std::string name;

  double distance(const Vec3& p, double t) const { return dot(p - point - motion.displacement(t), normal); }
};

// The faces of the box lower..upper, normals inward, all moving with `motion`; without the lid
// when open_top (the face of largest z).
std::vector<PlaneWall> box_walls(const Vec3& lower, const Vec3& upper, bool open_top, const SinusoidalMotion& motion);

}  // namespace nvs::dem
