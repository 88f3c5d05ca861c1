#include "sim/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <emmintrin.h>

#include "sim/texture.h"
#include "vilivo/core/counter_rng.h"

namespace vilivo::sim {

namespace {

// An approximately standard normal value from one 64-bit draw: the sum of four 16-bit uniforms
// (Irwin-Hall), scaled to unit variance. Its tails end at 3.46 sigma, which sensor noise never
// needs to pass; it costs one hash instead of a logarithm and a cosine.
float approxNormal(uint64_t r) {
  const float s = static_cast<float>((r & 0xffff) + ((r >> 16) & 0xffff) + ((r >> 32) & 0xffff) +
                                     (r >> 48));
  // mean 4 * 32767.5, variance 4 * (65536^2 - 1) / 12
  return (s - 131070.0f) * (1.0f / 37837.2f);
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

// One pixel's signal, its three channels side by side in SSE registers (the fourth lane unused),
// built in registers: a vector load of floats just stored one by one would stall on store
// forwarding. `noise_draws` is read only when noise is on.
void SensorModel::signal(const Eigen::Vector3f& radiance, float theta, float theta_max,
                         const uint64_t noise_draws[3], float out[4]) const {
  const float r = theta_max > 0.0f ? theta / theta_max : 0.0f;
  const float gain = exposure * std::max(0.0f, 1.0f - vignetting * r * r);
  __m128 s = _mm_mul_ps(_mm_set1_ps(gain), _mm_set_ps(0.0f, radiance[2], radiance[1], radiance[0]));
  if (noise) {
    const __m128 n = _mm_set_ps(0.0f, approxNormal(noise_draws[2]), approxNormal(noise_draws[1]),
                                approxNormal(noise_draws[0]));
    const __m128 variance = _mm_add_ps(_mm_div_ps(_mm_max_ps(s, _mm_setzero_ps()), _mm_set1_ps(full_well)),
                                       _mm_set1_ps(read_noise * read_noise));
    s = _mm_add_ps(s, _mm_mul_ps(_mm_sqrt_ps(variance), n));
  }
  _mm_storeu_ps(out, s);
}

void SensorModel::expose(const Eigen::Vector3f& radiance, float theta, float theta_max,
                         const uint64_t noise_draws[3], uint8_t rgb[3]) const {
  float s[4];
  signal(radiance, theta, theta_max, noise_draws, s);
  for (int c = 0; c < 3; ++c) rgb[c] = kSrgb(s[c]);
}

uint64_t SensorModel::noisePrefix(uint64_t seed, uint64_t frame_index, uint64_t camera) {
  return CounterRng::prefix(seed, RandomStream::kSensorNoise, frame_index, camera);
}

void SensorModel::exposePixel(const Eigen::Vector3f& radiance, float theta, float theta_max,
                              uint64_t noise_prefix, uint64_t pixel, uint8_t bgr[3]) const {
  uint64_t draws[3] = {0, 0, 0};
  if (noise) {
    const CounterRng rng = CounterRng::fromPrefix(noise_prefix, pixel);
    draws[0] = rng.at(0);
    draws[1] = rng.at(1);
    draws[2] = rng.at(2);
  }
  float s[4];
  signal(radiance, theta, theta_max, draws, s);
  bgr[0] = kSrgb(s[2]);
  bgr[1] = kSrgb(s[1]);
  bgr[2] = kSrgb(s[0]);
}

}  // namespace vilivo::sim
