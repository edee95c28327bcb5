// Rows of eight particles in AVX-512 registers, for the end of a step (finish_rows.cpp): an 8 x 8
// transpose turns the first or second cache line of eight packed particle records (simulation.hpp,
// one record per row) into one register per field (one lane per particle), and back; a
// deinterleave turns eight consecutive Vec3 (24 doubles) into one register per component. Pure data
// movement, so the arithmetic on the registers rounds exactly as the scalar code does. Compiled
// only where the machine has AVX-512 and FMA; elsewhere the engine uses its scalar loop alone.
#pragma once

#if defined(__AVX512F__) && defined(__FMA__)
#define NVS_DEM_AVX512_ROWS 1

#include <immintrin.h>

namespace nvs::dem::avx512 {

inline constexpr int row = 8;

// In place: rows[k] lane l becomes rows[l] lane k.
inline void transpose(__m512d rows[row]) {
  __m512d pairs[row], quads[row];
  for (int k = 0; k < row; k += 2) {
    pairs[k] = _mm512_unpacklo_pd(rows[k], rows[k + 1]);
    pairs[k + 1] = _mm512_unpackhi_pd(rows[k], rows[k + 1]);
  }
  // _mm512_shuffle_f64x2 picks 128-bit quarters: 0x88 the even ones of each source, 0xDD the odd.
  for (int h = 0; h < row; h += 4) {
    quads[h] = _mm512_shuffle_f64x2(pairs[h], pairs[h + 2], 0x88);
    quads[h + 1] = _mm512_shuffle_f64x2(pairs[h + 1], pairs[h + 3], 0x88);
    quads[h + 2] = _mm512_shuffle_f64x2(pairs[h], pairs[h + 2], 0xDD);
    quads[h + 3] = _mm512_shuffle_f64x2(pairs[h + 1], pairs[h + 3], 0xDD);
  }
  for (int k = 0; k < 4; ++k) {
    rows[k] = _mm512_shuffle_f64x2(quads[k], quads[k + 4], 0x88);
    rows[k + 4] = _mm512_shuffle_f64x2(quads[k], quads[k + 4], 0xDD);
  }
}

struct Components {
  __m512d x, y, z;
};

// Eight Vec3 {x, y, z} stored one after another.
inline Components deinterleave(const double* v) {
  const __m512d a = _mm512_loadu_pd(v), b = _mm512_loadu_pd(v + 8), c = _mm512_loadu_pd(v + 16);
  // Index k < 8 reads the first operand, 8 + k the second.
  const __m512i x_ab = _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0), x_c = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13);
  const __m512i y_ab = _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0), y_c = _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14);
  const __m512i z_ab = _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0), z_c = _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15);
  return {_mm512_permutex2var_pd(_mm512_permutex2var_pd(a, x_ab, b), x_c, c),
          _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, y_ab, b), y_c, c),
          _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, z_ab, b), z_c, c)};
}

// |x| + |y| + |z|, summed in that order (as the scalar code does).
inline __m512d l1_norm(__m512d x, __m512d y, __m512d z) {
  return _mm512_add_pd(_mm512_add_pd(_mm512_abs_pd(x), _mm512_abs_pd(y)), _mm512_abs_pd(z));
}

}  // namespace nvs::dem::avx512

#endif
