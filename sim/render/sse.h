// Small SSE2 helpers shared by the renderer's packet shading and the texture filter, four lanes
// at a time.
#pragma once

#include <emmintrin.h>

#include <cstdint>
#include <cstring>

namespace vilivo::sim {

// a where the mask is set, b elsewhere.
inline __m128 select(__m128 mask, __m128 a, __m128 b) {
  return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
}
inline __m128i select(__m128i mask, __m128i a, __m128i b) {
  return _mm_or_si128(_mm_and_si128(mask, a), _mm_andnot_si128(mask, b));
}

// a0 b0 + (a1 b1 + a2 b2): the order of Eigen's dot(), so that lanes match scalar code.
inline __m128 dot3(__m128 a0, __m128 a1, __m128 a2, __m128 b0, __m128 b1, __m128 b2) {
  return _mm_add_ps(_mm_mul_ps(a0, b0), _mm_add_ps(_mm_mul_ps(a1, b1), _mm_mul_ps(a2, b2)));
}

// The number of set lanes of a four-lane mask (a table: without -mpopcnt, __builtin_popcount is
// a library call).
inline int laneCount(__m128 mask) {
  static constexpr int8_t kBits[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
  return kBits[_mm_movemask_ps(mask)];
}

// Four bools (b[0..3]) as a mask.
inline __m128 mask4(const bool* b) {
  int32_t bytes;
  std::memcpy(&bytes, b, 4);
  const __m128i zero = _mm_setzero_si128();
  const __m128i lanes = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(bytes), zero), zero);
  return _mm_castsi128_ps(_mm_cmpgt_epi32(lanes, zero));
}

}  // namespace vilivo::sim
