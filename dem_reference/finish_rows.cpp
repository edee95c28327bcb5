// The end of a step on rows of eight particles at once (AVX-512): for each particle of a block the
// reactions of its pairs are added to its own force and torque, then the kick that completes the
// step and the kick and drift of the next (velocity Verlet, docs/dem.md), v += (dt/2) F/m twice and
// x += dt v, and the particle is packed for the next force loop (simulation.hpp). Bounds for that
// loop (the largest speeds, spins and moves, the displacements since the list build) are kept per
// lane and reduced at the end.
//
// The same operations in the same order on each lane as the scalar kick_drift (simulation.cpp),
// with the same fused multiply-adds, so the same trajectory bit for bit; the records go in and out
// of the registers by 8 x 8 transposes (rows_avx512.hpp), not through memory. Max and min reduce in
// any order; the velocity sum is summed per lane first, which changes its last bits, but it only
// sets the reference velocity of bounds that spare work (forces_on_particles), never a force.
// Its first version made the whole step on the Faraday box 1.10 times faster in flight and 1.065
// times pressed against the scalar loop, before two refinements (the commits that made them say how).
//
// Compiled only where the machine has AVX-512 and FMA (NVS_DEM_AVX512_ROWS); elsewhere finish_block
// runs its scalar loop alone.
#include "dem_reference/simulation.hpp"

#include "dem_reference/rows_avx512.hpp"

#ifdef NVS_DEM_AVX512_ROWS

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace nvs::dem {

std::size_t Simulation::finish_rows(std::size_t block, bool kick, const Vec3* own_force, const Vec3* own_torque, DriftTally& drifted) {
  using namespace avx512;
  const Particles& p = state_.particles;
  const __m512d half_dt = _mm512_set1_pd(0.5 * settings_.time_step), dt = _mm512_set1_pd(settings_.time_step);
  const __m512d ref_vx = _mm512_set1_pd(reference_velocity_.x), ref_vy = _mm512_set1_pd(reference_velocity_.y),
                ref_vz = _mm512_set1_pd(reference_velocity_.z);
  __m512d max_move2 = _mm512_setzero_pd(), speed_bound = max_move2, relative_speed_bound = max_move2, spin_bound = max_move2;
  __m512d sum_vx = max_move2, sum_vy = max_move2, sum_vz = max_move2;
  const __m512d inf = _mm512_set1_pd(DisplacementBox::inf);
  __m512d low_x = inf, low_y = inf, low_z = inf;
  __m512d high_x = _mm512_sub_pd(_mm512_setzero_pd(), inf), high_y = high_x, high_z = high_x;
  // Local pointers: the vector stores may alias any member, which the compiler would otherwise
  // reload after each.
  const bool contacts = settings_.particle_contacts;
  const std::uint8_t* const gathers = gathers_reactions_.data();
  double* const reaction_force = &reaction_force_.data()->x;
  double* const reaction_torque = &reaction_torque_.data()->x;
  double* const packed = &packed_.data()->at.x;
  double* const relative_speed_out = relative_speed_.data();
  const double *const inv_mass = p.inv_mass.data(), *const inv_inertia = p.inv_inertia.data();
  const double *const reference_x = state_.reference_x.data(), *const reference_y = state_.reference_y.data(),
                      *const reference_z = state_.reference_z.data();
  const double *const scan_x = scan_x_.data(), *const scan_y = scan_y_.data(), *const scan_z = scan_z_.data();
  constexpr int record = sizeof(Packed) / sizeof(double), line = record / 2;
  const std::size_t first = block * particles_per_block, end = block_end(block);
  std::size_t j = first;
  for (; j + row <= end; j += row) {
    const std::size_t in_block = j - first;
    Components f = deinterleave(&own_force[in_block].x), t = deinterleave(&own_torque[in_block].x);
    if (contacts) {
      // A particle that gathers its reactions (see finish_block) sums them into its slot of
      // reaction_force_, which the pair loop leaves at zero for it.
      std::uint64_t row_gathers;  // the row's eight flags at once: almost always none
      std::memcpy(&row_gathers, gathers + j, sizeof row_gathers);
      for (std::size_t k = j; row_gathers != 0 && k < j + row; ++k) {
        if (gathers[k]) gather_reactions(k, reaction_force_[k], reaction_torque_[k]);
      }
      double* const rf_row = reaction_force + 3 * j;
      double* const rt_row = reaction_torque + 3 * j;
      const Components rf = deinterleave(rf_row), rt = deinterleave(rt_row);
      f = {_mm512_add_pd(rf.x, f.x), _mm512_add_pd(rf.y, f.y), _mm512_add_pd(rf.z, f.z)};
      t = {_mm512_add_pd(rt.x, t.x), _mm512_add_pd(rt.y, t.y), _mm512_add_pd(rt.z, t.z)};
      for (int k = 0; k < 3 * row; k += row) {
        _mm512_storeu_pd(rf_row + k, _mm512_setzero_pd());
        _mm512_storeu_pd(rt_row + k, _mm512_setzero_pd());
      }
    }
    double* const records = packed + j * record;
    __m512d at[row], motion[row];
    for (int k = 0; k < row; ++k) {
      at[k] = _mm512_load_pd(records + k * record);
      motion[k] = _mm512_load_pd(records + k * record + line);
    }
    transpose(at);      // x y z r v_step.xyz w_step.x
    transpose(motion);  // w_step.yz v_half.xyz w_half.xyz
    const __m512d a = _mm512_mul_pd(half_dt, _mm512_loadu_pd(inv_mass + j));
    const __m512d b = _mm512_mul_pd(half_dt, _mm512_loadu_pd(inv_inertia + j));
    __m512d vx = motion[2], vy = motion[3], vz = motion[4], wx = motion[5], wy = motion[6], wz = motion[7];
    if (kick) {  // the second half of this step's kick (none before the first force)
      vx = _mm512_fmadd_pd(a, f.x, vx); vy = _mm512_fmadd_pd(a, f.y, vy); vz = _mm512_fmadd_pd(a, f.z, vz);
      wx = _mm512_fmadd_pd(b, t.x, wx); wy = _mm512_fmadd_pd(b, t.y, wy); wz = _mm512_fmadd_pd(b, t.z, wz);
    }
    // The next step's first half kick with the same forces, its drift, and the velocities
    // predicted at its end for the dashpots (kick_drift).
    vx = _mm512_fmadd_pd(a, f.x, vx); vy = _mm512_fmadd_pd(a, f.y, vy); vz = _mm512_fmadd_pd(a, f.z, vz);
    wx = _mm512_fmadd_pd(b, t.x, wx); wy = _mm512_fmadd_pd(b, t.y, wy); wz = _mm512_fmadd_pd(b, t.z, wz);
    const __m512d x = _mm512_fmadd_pd(dt, vx, at[0]), y = _mm512_fmadd_pd(dt, vy, at[1]), z = _mm512_fmadd_pd(dt, vz, at[2]);
    const __m512d vsx = _mm512_fmadd_pd(a, f.x, vx), vsy = _mm512_fmadd_pd(a, f.y, vy), vsz = _mm512_fmadd_pd(a, f.z, vz);
    const __m512d wsx = _mm512_fmadd_pd(b, t.x, wx), wsy = _mm512_fmadd_pd(b, t.y, wy), wsz = _mm512_fmadd_pd(b, t.z, wz);
    const __m512d r = at[3];
    __m512d packed_at[row] = {x, y, z, r, vsx, vsy, vsz, wsx}, packed_motion[row] = {wsy, wsz, vx, vy, vz, wx, wy, wz};
    transpose(packed_at);
    transpose(packed_motion);
    for (int k = 0; k < row; ++k) {
      _mm512_store_pd(records + k * record, packed_at[k]);
      _mm512_store_pd(records + k * record + line, packed_motion[k]);
    }
    const __m512d relative_speed = l1_norm(_mm512_sub_pd(vsx, ref_vx), _mm512_sub_pd(vsy, ref_vy), _mm512_sub_pd(vsz, ref_vz));
    _mm512_storeu_pd(relative_speed_out + j, relative_speed);
    speed_bound = _mm512_max_pd(speed_bound, l1_norm(vsx, vsy, vsz));
    relative_speed_bound = _mm512_max_pd(relative_speed_bound, relative_speed);
    spin_bound = _mm512_max_pd(spin_bound, _mm512_mul_pd(r, l1_norm(wsx, wsy, wsz)));
    sum_vx = _mm512_add_pd(sum_vx, vsx); sum_vy = _mm512_add_pd(sum_vy, vsy); sum_vz = _mm512_add_pd(sum_vz, vsz);
    const __m512d dx = _mm512_sub_pd(x, _mm512_loadu_pd(reference_x + j)), dy = _mm512_sub_pd(y, _mm512_loadu_pd(reference_y + j)),
                  dz = _mm512_sub_pd(z, _mm512_loadu_pd(reference_z + j));
    low_x = _mm512_min_pd(low_x, dx); low_y = _mm512_min_pd(low_y, dy); low_z = _mm512_min_pd(low_z, dz);
    high_x = _mm512_max_pd(high_x, dx); high_y = _mm512_max_pd(high_y, dy); high_z = _mm512_max_pd(high_z, dz);
    const __m512d mx = _mm512_sub_pd(x, _mm512_loadu_pd(scan_x + j)), my = _mm512_sub_pd(y, _mm512_loadu_pd(scan_y + j)),
                  mz = _mm512_sub_pd(z, _mm512_loadu_pd(scan_z + j));
    max_move2 = _mm512_max_pd(max_move2, _mm512_fmadd_pd(mz, mz, _mm512_fmadd_pd(my, my, _mm512_mul_pd(mx, mx))));
  }
  if (j == first) return j;
  drifted.max_move2 = std::max(drifted.max_move2, _mm512_reduce_max_pd(max_move2));
  drifted.speed_bound = std::max(drifted.speed_bound, _mm512_reduce_max_pd(speed_bound));
  drifted.relative_speed_bound = std::max(drifted.relative_speed_bound, _mm512_reduce_max_pd(relative_speed_bound));
  drifted.spin_bound = std::max(drifted.spin_bound, _mm512_reduce_max_pd(spin_bound));
  drifted.velocity_sum += Vec3{_mm512_reduce_add_pd(sum_vx), _mm512_reduce_add_pd(sum_vy), _mm512_reduce_add_pd(sum_vz)};
  drifted.displacements.add(Vec3{_mm512_reduce_min_pd(low_x), _mm512_reduce_min_pd(low_y), _mm512_reduce_min_pd(low_z)});
  drifted.displacements.add(Vec3{_mm512_reduce_max_pd(high_x), _mm512_reduce_max_pd(high_y), _mm512_reduce_max_pd(high_z)});
  return j;
}

}  // namespace nvs::dem

#endif
