// SensorModel::exposePixels sixteen pixels at a time, for CPUs with AVX-512 (F, BW, DQ, VL):
// pixel for pixel the operations of sensor_model.cc, in the same order, so the same bytes (the
// 64-bit hashes in 64-bit multiplies, the Irwin-Hall sums through psadbw, IEEE arithmetic,
// compiled with -ffp-contract=off as texture_avx512.cc is).
//
// Compiled on its own (not in a unity file): VILIVO_AVX512_BEGIN must not reach other files.
#include <immintrin.h>

#include <cstdint>

#include "vilivo/core/avx512.h"
#include "sim/render/sensor_model.h"

VILIVO_AVX512_BEGIN

namespace vilivo::sim {

namespace {

// splitmix64 (vilivo/core/counter_rng.h) on eight 64-bit lanes.
inline __m512i splitmix64x8(__m512i x) {
  x = _mm512_add_epi64(x, _mm512_set1_epi64(static_cast<long long>(0x9e3779b97f4a7c15ULL)));
  x = _mm512_mullo_epi64(_mm512_xor_si512(x, _mm512_srli_epi64(x, 30)),
                         _mm512_set1_epi64(static_cast<long long>(0xbf58476d1ce4e5b9ULL)));
  x = _mm512_mullo_epi64(_mm512_xor_si512(x, _mm512_srli_epi64(x, 27)),
                         _mm512_set1_epi64(static_cast<long long>(0x94d049bb133111ebULL)));
  return _mm512_xor_si512(x, _mm512_srli_epi64(x, 31));
}

}  // namespace

void SensorModel::exposePixelsAvx512(float theta_max, uint64_t noise_prefix, Pixels* p) const {
  const int n = p->count;
  if (n <= 0) return;
  const __mmask16 live = static_cast<__mmask16>((1u << n) - 1);
  const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f);
  // signals(): exposure and vignetting (std::max(0, x) is max(x, 0) in SSE's operand order)
  const float inv_theta_max = theta_max > 0.0f ? 1.0f / theta_max : 0.0f;
  const __m512 r = _mm512_mul_ps(_mm512_maskz_loadu_ps(live, p->theta), _mm512_set1_ps(inv_theta_max));
  const __m512 gain = _mm512_mul_ps(
      _mm512_set1_ps(exposure),
      _mm512_max_ps(_mm512_sub_ps(one, _mm512_mul_ps(_mm512_mul_ps(_mm512_set1_ps(vignetting), r), r)), zero));
  // noiseDraws(): the pixels' keys, eight a register
  const __m512i index_lo = _mm512_maskz_loadu_epi64(static_cast<__mmask8>(live), p->index);
  const __m512i index_hi = _mm512_maskz_loadu_epi64(static_cast<__mmask8>(live >> 8), p->index + 8);
  constexpr uint64_t kChannel[3] = {0x8e4b6d1f3a5c2971ULL, 0x3c9a7e25d10b64f3ULL, 0xd2f1058b97a3ce4dULL};
  const float inv_full_well = 1.0f / full_well, read_variance = read_noise * read_noise;
  alignas(64) int index[3][16];
  for (int c = 0; c < 3; ++c) {
    const __m512 radiance = _mm512_maskz_loadu_ps(live, p->radiance[c]);
    __m512 s = _mm512_mul_ps(gain, radiance);
    if (noise) {
      const __m512i key = _mm512_set1_epi64(static_cast<long long>(noise_prefix ^ kChannel[c]));
      // approxNormal4(): the draw's eight bytes summed, to unit variance
      const __m512i sad_lo = _mm512_sad_epu8(splitmix64x8(_mm512_xor_si512(key, index_lo)), _mm512_setzero_si512());
      const __m512i sad_hi = _mm512_sad_epu8(splitmix64x8(_mm512_xor_si512(key, index_hi)), _mm512_setzero_si512());
      const __m512i sums = _mm512_inserti64x4(_mm512_castsi256_si512(_mm512_cvtepi64_epi32(sad_lo)),
                                              _mm512_cvtepi64_epi32(sad_hi), 1);
      const __m512 normal = _mm512_mul_ps(_mm512_sub_ps(_mm512_cvtepi32_ps(sums), _mm512_set1_ps(1020.0f)),
                                          _mm512_set1_ps(1.0f / 209.021530f));
      const __m512 sigma = _mm512_sqrt_ps(_mm512_add_ps(
          _mm512_mul_ps(_mm512_max_ps(zero, s), _mm512_set1_ps(inv_full_well)), _mm512_set1_ps(read_variance)));
      s = _mm512_add_ps(s, _mm512_mul_ps(sigma, normal));
    }
    // SrgbEncoder: the table index of clamp(s, 0, 1)
    const __m512 clamped = _mm512_min_ps(_mm512_max_ps(s, zero), one);
    _mm512_store_si512(index[c], _mm512_cvttps_epi32(_mm512_add_ps(
                                     _mm512_mul_ps(clamped, _mm512_set1_ps(static_cast<float>(kSrgbSteps))),
                                     _mm512_set1_ps(0.5f))));
  }
  const uint8_t* table = srgbTable();
  for (int k = 0; k < n; ++k) {
    p->bgr[k][0] = table[index[2][k]];
    p->bgr[k][1] = table[index[1][k]];
    p->bgr[k][2] = table[index[0][k]];
  }
}

}  // namespace vilivo::sim

VILIVO_AVX512_END
