#include "sim/render/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <emmintrin.h>

#include "vilivo/core/avx512.h"
#include "sim/render/texture.h"
#include "vilivo/core/counter_rng.h"

namespace vilivo::sim {

namespace {

// Approximately standard normal values from 64-bit draws, four at a time: the eight bytes of a
// draw, uniform on 0..255, summed (Irwin-Hall with n = 8; psadbw adds eight bytes in one
// instruction) and scaled to unit variance. The tails end at 4.9 sigma, which sensor noise never
// needs to pass; a value costs one hash instead of a logarithm and a cosine.
inline __m128 approxNormal4(const uint64_t draws[4]) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i a = _mm_sad_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(draws)), zero);
  const __m128i b = _mm_sad_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(draws + 2)), zero);
  const __m128 sums = _mm_cvtepi32_ps(_mm_castps_si128(
      _mm_shuffle_ps(_mm_castsi128_ps(a), _mm_castsi128_ps(b), _MM_SHUFFLE(2, 0, 2, 0))));
  // mean 8 * 127.5, variance 8 * (256^2 - 1) / 12
  return _mm_mul_ps(_mm_sub_ps(sums, _mm_set1_ps(1020.0f)), _mm_set1_ps(1.0f / 209.021530f));
}

// round(255 * sRGB(s)) for s in [0, 1], tabulated at 1/65536 steps (the steepest part of the
// curve, near black, moves 0.05 DN a step).
struct SrgbEncoder {
  static constexpr int kSteps = 65536;
  uint8_t table[kSteps + 1];
  SrgbEncoder() {
    for (int i = 0; i <= kSteps; ++i)
      table[i] = static_cast<uint8_t>(std::lround(255.0f * linearToSrgb(static_cast<float>(i) / kSteps)));
  }
  uint8_t operator()(float s) const {
    const float x = std::clamp(s, 0.0f, 1.0f) * kSteps + 0.5f;
    return table[static_cast<int>(x)];
  }
};

const SrgbEncoder kSrgb;

}  // namespace

void SensorModel::signals(int n, const float radiance[3][Pixels::kMax], const float theta[Pixels::kMax],
                          float theta_max, const uint64_t draws[3][Pixels::kMax],
                          float out[3][Pixels::kMax]) const {
  const float inv_theta_max = theta_max > 0.0f ? 1.0f / theta_max : 0.0f;
  const float inv_full_well = 1.0f / full_well, read_variance = read_noise * read_noise;
  alignas(16) float gain[Pixels::kMax];
  for (int k = 0; k < n; ++k) {
    const float r = theta[k] * inv_theta_max;
    gain[k] = exposure * std::max(0.0f, 1.0f - vignetting * r * r);
  }
  for (int c = 0; c < 3; ++c) {
    if (!noise) {
      for (int k = 0; k < n; ++k) out[c][k] = gain[k] * radiance[c][k];
      continue;
    }
    alignas(16) float normal[Pixels::kMax];
    for (int k = 0; k < n; k += 4) _mm_store_ps(normal + k, approxNormal4(&draws[c][k]));
    // Four at a time in SSE (std::sqrt stays scalar for errno's sake; the square root is
    // correctly rounded either way), the rest one by one.
    int k = 0;
    const __m128 zero = _mm_setzero_ps(), a = _mm_set1_ps(inv_full_well), b = _mm_set1_ps(read_variance);
    for (; k + 4 <= n; k += 4) {
      const __m128 s = _mm_mul_ps(_mm_loadu_ps(gain + k), _mm_loadu_ps(radiance[c] + k));
      const __m128 sigma = _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(_mm_max_ps(zero, s), a), b));  // max(0, s): std::max(s, 0)
      _mm_storeu_ps(out[c] + k, _mm_add_ps(s, _mm_mul_ps(sigma, _mm_load_ps(normal + k))));
    }
    for (; k < n; ++k) {
      const float s = gain[k] * radiance[c][k];
      out[c][k] = s + std::sqrt(std::max(s, 0.0f) * inv_full_well + read_variance) * normal[k];
    }
  }
}

void SensorModel::expose(const Eigen::Vector3f& radiance, float theta, float theta_max,
                         const uint64_t noise_draws[3], uint8_t rgb[3]) const {
  alignas(16) float L[3][Pixels::kMax], t[Pixels::kMax] = {theta}, s[3][Pixels::kMax];
  alignas(16) uint64_t draws[3][Pixels::kMax] = {};
  for (int c = 0; c < 3; ++c) {
    L[c][0] = radiance[c];
    draws[c][0] = noise_draws[c];
  }
  signals(1, L, t, theta_max, draws, s);
  for (int c = 0; c < 3; ++c) rgb[c] = kSrgb(s[c][0]);
}

uint64_t SensorModel::noisePrefix(uint64_t seed, uint64_t frame_index, uint64_t camera) {
  return CounterRng::prefix(seed, RandomStream::kSensorNoise, frame_index, camera);
}

void SensorModel::exposePixel(const Eigen::Vector3f& radiance, float theta, float theta_max,
                              uint64_t noise_prefix, uint64_t pixel, uint8_t bgr[3]) const {
  Pixels p;
  p.count = 1;
  for (int c = 0; c < 3; ++c) p.radiance[c][0] = radiance[c];
  p.theta[0] = theta;
  p.index[0] = pixel;
  p.bgr[0] = bgr;
  exposePixels(theta_max, noise_prefix, &p);
}

void SensorModel::noiseDraws(uint64_t noise_prefix, uint64_t pixel, uint64_t draws[3]) {
  // Distinct inputs to a strong 64-bit mixer: pixel indices are far below the constants' bits.
  constexpr uint64_t kChannel[3] = {0x8e4b6d1f3a5c2971ULL, 0x3c9a7e25d10b64f3ULL, 0xd2f1058b97a3ce4dULL};
  for (int c = 0; c < 3; ++c) draws[c] = splitmix64(noise_prefix ^ pixel ^ kChannel[c]);
}

const uint8_t* SensorModel::srgbTable() {
  static_assert(SrgbEncoder::kSteps == kSrgbSteps);
  return kSrgb.table;
}

void SensorModel::exposePixels(float theta_max, uint64_t noise_prefix, Pixels* p, bool allow_avx512) const {
  if (allow_avx512 && cpuHasAvx512()) {
    exposePixelsAvx512(theta_max, noise_prefix, p);
    return;
  }
  const int n = p->count;
  alignas(16) float s[3][Pixels::kMax];
  alignas(16) uint64_t draws[3][Pixels::kMax];
  if (noise) {
    for (int k = 0; k < n; ++k) {
      uint64_t d[3];
      noiseDraws(noise_prefix, p->index[k], d);
      for (int c = 0; c < 3; ++c) draws[c][k] = d[c];
    }
    for (int k = n; k % 4; ++k)  // the last four's unused lanes
      for (int c = 0; c < 3; ++c) draws[c][k] = 0;
  }
  signals(n, p->radiance, p->theta, theta_max, draws, s);
  for (int k = 0; k < n; ++k) {
    p->bgr[k][0] = kSrgb(s[2][k]);
    p->bgr[k][1] = kSrgb(s[1][k]);
    p->bgr[k][2] = kSrgb(s[0][k]);
  }
}

}  // namespace vilivo::sim
