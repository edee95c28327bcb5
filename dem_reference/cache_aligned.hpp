// Per-particle arrays start on a cache line (64 bytes). The force loop hands out blocks of 64
// particles to threads; with aligned arrays no cache line holds data of two blocks, so two threads
// never write the same line (false sharing made two threads slower than one, measured).
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace nvs::dem {

inline constexpr std::size_t cache_line = 64;

template <class T>
struct CacheAlignedAllocator {
  using value_type = T;
  CacheAlignedAllocator() = default;
  template <class U>
  CacheAlignedAllocator(const CacheAlignedAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{cache_line})); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t{cache_line}); }
  template <class U>
  bool operator==(const CacheAlignedAllocator<U>&) const { return true; }
};

template <class T>
using aligned_vector = std::vector<T, CacheAlignedAllocator<T>>;

}  // namespace nvs::dem
