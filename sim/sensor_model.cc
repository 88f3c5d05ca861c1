#include "sim/sensor_model.h"

#include <algorithm>
#include <cmath>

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

void SensorModel::signals(int n, const float radiance[3][Pixels::kMax], const float theta[Pixels::kMax],
                          float theta_max, const float normal[3][Pixels::kMax],
                          float out[3][Pixels::kMax]) const {
  const float read_variance = read_noise * read_noise;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < n; ++k) {
      const float r = theta_max > 0.0f ? theta[k] / theta_max : 0.0f;
      const float gain = exposure * std::max(0.0f, 1.0f - vignetting * r * r);
      const float s = gain * radiance[c][k];
      const float variance = std::max(s, 0.0f) / full_well + read_variance;
      out[c][k] = noise ? s + std::sqrt(variance) * normal[c][k] : s;
    }
}

void SensorModel::expose(const Eigen::Vector3f& radiance, float theta, float theta_max,
                         const uint64_t noise_draws[3], uint8_t rgb[3]) const {
  alignas(16) float L[3][Pixels::kMax], t[Pixels::kMax] = {theta}, z[3][Pixels::kMax], s[3][Pixels::kMax];
  for (int c = 0; c < 3; ++c) {
    L[c][0] = radiance[c];
    z[c][0] = noise ? approxNormal(noise_draws[c]) : 0.0f;
  }
  signals(1, L, t, theta_max, z, s);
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

void SensorModel::exposePixels(float theta_max, uint64_t noise_prefix, Pixels* p) const {
  const int n = p->count;
  alignas(16) float z[3][Pixels::kMax], s[3][Pixels::kMax];
  for (int k = 0; k < n; ++k) {
    if (!noise) break;
    const CounterRng rng = CounterRng::fromPrefix(noise_prefix, p->index[k]);
    for (int c = 0; c < 3; ++c) z[c][k] = approxNormal(rng.at(c));
  }
  signals(n, p->radiance, p->theta, theta_max, z, s);
  for (int k = 0; k < n; ++k) {
    p->bgr[k][0] = kSrgb(s[2][k]);
    p->bgr[k][1] = kSrgb(s[1][k]);
    p->bgr[k][2] = kSrgb(s[0][k]);
  }
}

}  // namespace vilivo::sim
