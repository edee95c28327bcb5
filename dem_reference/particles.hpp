// The particles of a DEM run (thesis eq. 2.1-2.4): soft spheres with position, velocity, angular
// velocity, the force and torque of the current step, radius and mass. Stored per component, so
// the force and integration loops stream through contiguous arrays. `id` is the particle's
// identity in the scene (its order of creation); the engine may reorder particles for locality
// and writes output in id order.
#pragma once

#include "dem_reference/cache_aligned.hpp"
#include "dem_reference/vec3.hpp"

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace nvs::dem {

struct Particles {
  aligned_vector<double> x, y, z;
  aligned_vector<double> vx, vy, vz;
  aligned_vector<double> wx, wy, wz;
  aligned_vector<double> fx, fy, fz;
  aligned_vector<double> tx, ty, tz;
  aligned_vector<double> radius, mass, inv_mass, inv_inertia;
  aligned_vector<std::int64_t> id;

  std::size_t size() const { return x.size(); }
  void add(const Vec3& position, const Vec3& velocity, const Vec3& angular_velocity, double r, double density);
  Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  Vec3 angular_velocity(std::size_t i) const { return {wx[i], wy[i], wz[i]}; }
  // Applies the same reordering to every array: new index k holds old particle order[k] (a subset
  // of the particles keeps only those).
  void permute(const std::vector<std::uint32_t>& order);
};

// Diameters drawn from a Gaussian of mean `mean` and standard deviation `sd`, redrawn outside
// mean +- clip_sigma sd (a clipped Gaussian); sd = 0 gives a monodisperse set.
std::vector<double> polydisperse_diameters(std::size_t count, double mean, double sd, double clip_sigma,
                                           std::mt19937_64& stream);

}  // namespace nvs::dem
