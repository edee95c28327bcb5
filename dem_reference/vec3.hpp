// A 3-vector for the DEM engine's geometry (contact normals, relative velocities, torques). Plain
// value type over its component: double for one contact (Vec3), or a SIMD vector of doubles for a
// lane of contacts at once (contact_batch.hpp), so the contact laws are written once for both. The
// particle arrays themselves are stored per component (particles.hpp) so the hot loops stream
// through memory.
#pragma once

#include <cmath>
#include <type_traits>

namespace nvs::dem {

template <class T>
struct Vector3 {
  T x{}, y{}, z{};

  Vector3& operator+=(const Vector3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  Vector3& operator-=(const Vector3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
  Vector3& operator*=(const std::type_identity_t<T>& s) { x *= s; y *= s; z *= s; return *this; }
};

using Vec3 = Vector3<double>;

template <class T>
Vector3<T> operator+(Vector3<T> a, const Vector3<T>& b) { return a += b; }
template <class T>
Vector3<T> operator-(Vector3<T> a, const Vector3<T>& b) { return a -= b; }
template <class T>
Vector3<T> operator-(const Vector3<T>& a) { return {-a.x, -a.y, -a.z}; }
template <class T>
Vector3<T> operator*(const std::type_identity_t<T>& s, Vector3<T> a) { return a *= s; }
template <class T>
Vector3<T> operator*(Vector3<T> a, const std::type_identity_t<T>& s) { return a *= s; }
template <class T>
T dot(const Vector3<T>& a, const Vector3<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T>
Vector3<T> cross(const Vector3<T>& a, const Vector3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
T norm_squared(const Vector3<T>& a) { return dot(a, a); }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// a * b + c rounded once where the machine has a fused multiply-add, and as written where it has
// none: the same at every call site, whatever the compiler inlines or vectorises. The integrator
// uses it so that a restart repeats a run's rounding bit for bit (left to itself, GCC fused some
// copies of the same kick and vectorised others without fusing).
inline double mul_add(double a, double b, double c) {
#ifdef __FMA__
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}
inline Vec3 mul_add(double s, const Vec3& v, const Vec3& c) { return {mul_add(s, v.x, c.x), mul_add(s, v.y, c.y), mul_add(s, v.z, c.z)}; }

}  // namespace nvs::dem
