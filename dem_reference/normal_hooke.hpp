// Normal elastic law: the linear spring of thesis eq. 2.5, F = k_n delta_n along -n.
#pragma once

namespace nvs::dem {

struct HookeNormal {
  double k_n = 0.0;  // N/m

  template <class T>
  T force(const T& overlap) const { return k_n * overlap; }
  template <class T>
  T energy(const T& overlap) const { return 0.5 * k_n * overlap * overlap; }
};

}  // namespace nvs::dem
