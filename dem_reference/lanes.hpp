// One SIMD register of doubles (std::experimental::simd, the Parallelism TS v2 in libstdc++): the
// force loop evaluates the contact laws on this many contacts at once (contact_batch.hpp). Its width
// is the machine's (8 with AVX-512, 4 with AVX2, 2 with SSE2) and never changes a result's
// dependence on the thread count. `choose(m, a, b)` is a per-lane a where m holds, b elsewhere, and
// plain m ? a : b on one double, and `any_of(m)` whether m holds on any lane, so a law's cases are
// written once for both.
#pragma once

#include "dem_reference/vec3.hpp"

#include <cstddef>
#include <experimental/simd>

namespace nvs::dem {

namespace stdx = std::experimental;
using Lanes = stdx::native_simd<double>;
using LaneMask = Lanes::mask_type;
inline constexpr std::size_t lane_count = Lanes::size();

inline double choose(bool m, double a, double b) { return m ? a : b; }
inline bool any_of(bool m) { return m; }
using stdx::any_of;
inline Lanes choose(const LaneMask& m, const Lanes& a, const Lanes& b) {
  Lanes r = b;
  stdx::where(m, r) = a;
  return r;
}
template <class Mask, class T>
Vector3<T> choose(const Mask& m, const Vector3<T>& a, const Vector3<T>& b) {
  return {choose(m, a.x, b.x), choose(m, a.y, b.y), choose(m, a.z, b.z)};
}

}  // namespace nvs::dem
