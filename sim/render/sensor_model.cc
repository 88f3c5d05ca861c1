#include "sim/render/sensor_model.h"

// The signals' arithmetic once for every SIMD target (Highway's foreach_target): IEEE products,
// sums and square roots in the same order on each, so the same bytes.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sim/render/sensor_model.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sim/render/texture.h"
#include "vilivo/core/counter_rng.h"

#ifndef VILIVO_SIM_SENSOR_MODEL_ONCE
#define VILIVO_SIM_SENSOR_MODEL_ONCE
namespace vilivo::sim::sensor {

constexpr int kMax = SensorModel::Pixels::kMax;

// The sum of a 64-bit draw's eight bytes, each uniform on 0..255 (Irwin-Hall with n = 8): the
// bytes added in pairs, then the pairs, then the halves.
inline int32_t byteSum(uint64_t x) {
  x = (x & 0x00FF00FF00FF00FFULL) + ((x >> 8) & 0x00FF00FF00FF00FFULL);
  x = (x & 0x0000FFFF0000FFFFULL) + ((x >> 16) & 0x0000FFFF0000FFFFULL);
  return static_cast<int32_t>((x & 0xFFFFFFFFULL) + (x >> 32));
}

// What the kernel needs of a SensorModel.
struct Constants {
  float exposure, vignetting, inv_full_well, read_variance, inv_theta_max;
  bool noise;
};

}  // namespace vilivo::sim::sensor
#endif

HWY_BEFORE_NAMESPACE();
namespace vilivo::sim::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The sRGB table index of n pixels' linear signals after exposure, vignetting and noise, a vector
// of pixels at a time. The normal draw is the Irwin-Hall sum scaled to unit variance (the tails
// end at 4.9 sigma, which sensor noise never needs to pass; a value costs one hash instead of a
// logarithm and a cosine). Lanes from n on are zeros.
void SrgbIndices(const sensor::Constants& k, int n, const float radiance[3][sensor::kMax],
                 const float theta[sensor::kMax], const int32_t sums[3][sensor::kMax],
                 int32_t index[3][sensor::kMax]) {
  constexpr int kMax = sensor::kMax;
  const hn::CappedTag<float, kMax> d;
  const hn::RebindToSigned<decltype(d)> di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  for (int i = 0; i < n; i += lanes) {
    // gain = exposure * max(0, 1 - vignetting * r * r), r = theta / theta_max
    const auto r = hn::Mul(hn::LoadU(d, theta + i), hn::Set(d, k.inv_theta_max));
    const auto gain = hn::Mul(hn::Set(d, k.exposure),
                              hn::Max(hn::Sub(one, hn::Mul(hn::Mul(hn::Set(d, k.vignetting), r), r)), zero));
    for (int c = 0; c < 3; ++c) {
      auto s = hn::Mul(gain, hn::LoadU(d, radiance[c] + i));
      if (k.noise) {
        // mean 8 * 127.5, variance 8 * (256^2 - 1) / 12
        const auto normal = hn::Mul(hn::Sub(hn::ConvertTo(d, hn::LoadU(di, sums[c] + i)), hn::Set(d, 1020.0f)),
                                    hn::Set(d, 1.0f / 209.021530f));
        const auto sigma = hn::Sqrt(
            hn::Add(hn::Mul(hn::Max(s, zero), hn::Set(d, k.inv_full_well)), hn::Set(d, k.read_variance)));
        s = hn::Add(s, hn::Mul(sigma, normal));
      }
      // round(255 * sRGB(clamp(s, 0, 1))) is tabulated at 1 / kSrgbSteps: the index, truncated
      const auto x = hn::Add(hn::Mul(hn::Min(hn::Max(s, zero), one), hn::Set(d, static_cast<float>(65536))),
                             hn::Set(d, 0.5f));
      hn::StoreU(hn::ConvertTo(di, x), di, index[c] + i);
    }
  }
}

#if HWY_TARGET != HWY_SCALAR
// The low 64 bits of a * b in each 64-bit lane, from 32-bit products (no target but AVX-512 has a
// 64-bit multiply).
template <class V64>
HWY_INLINE V64 mul64(V64 a, V64 b) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  return hn::Mul(a, b);
#else
  const hn::DFromV<V64> d64;
  const hn::Repartition<uint32_t, decltype(d64)> d32;
  const V64 low = hn::MulEven(hn::BitCast(d32, a), hn::BitCast(d32, b));
  const V64 cross = hn::Add(hn::MulEven(hn::BitCast(d32, a), hn::BitCast(d32, hn::ShiftRight<32>(b))),
                            hn::MulEven(hn::BitCast(d32, hn::ShiftRight<32>(a)), hn::BitCast(d32, b)));
  return hn::Add(low, hn::ShiftLeft<32>(cross));
#endif
}
#endif

// The Irwin-Hall sums of the three channels' draws of n pixels (SensorModel::noiseDraws, then the
// eight bytes of each summed): splitmix64 in 64-bit lanes, the byte sums by SumsOf8.
void NoiseSums(uint64_t noise_prefix, int n, const uint64_t pixel[sensor::kMax], int32_t sums[3][sensor::kMax]) {
  constexpr uint64_t kChannel[3] = {0x8e4b6d1f3a5c2971ULL, 0x3c9a7e25d10b64f3ULL, 0xd2f1058b97a3ce4dULL};
#if HWY_TARGET == HWY_SCALAR
  for (int k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) sums[c][k] = sensor::byteSum(splitmix64(noise_prefix ^ pixel[k] ^ kChannel[c]));
#else
  const hn::CappedTag<uint64_t, sensor::kMax> d64;
  const hn::Repartition<uint8_t, decltype(d64)> d8;
  const hn::Rebind<uint32_t, decltype(d64)> d32;
  for (int i = 0; i < n; i += static_cast<int>(hn::Lanes(d64))) {
    const auto index = hn::LoadU(d64, pixel + i);
    for (int c = 0; c < 3; ++c) {
      // splitmix64 (vilivo/core/counter_rng.h)
      auto x = hn::Add(hn::Xor(hn::Set(d64, noise_prefix ^ kChannel[c]), index), hn::Set(d64, 0x9e3779b97f4a7c15ULL));
      x = mul64(hn::Xor(x, hn::ShiftRight<30>(x)), hn::Set(d64, 0xbf58476d1ce4e5b9ULL));
      x = mul64(hn::Xor(x, hn::ShiftRight<27>(x)), hn::Set(d64, 0x94d049bb133111ebULL));
      x = hn::Xor(x, hn::ShiftRight<31>(x));
      hn::StoreU(hn::TruncateTo(d32, hn::SumsOf8(hn::BitCast(d8, x))), d32, reinterpret_cast<uint32_t*>(sums[c] + i));
    }
  }
#endif
}

}  // namespace vilivo::sim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vilivo::sim {

HWY_EXPORT(NoiseSums);
HWY_EXPORT(SrgbIndices);

namespace {

// round(255 * sRGB(s)) for s in [0, 1], tabulated at 1/65536 steps (the steepest part of the
// curve, near black, moves 0.05 DN a step).
struct SrgbEncoder {
  static constexpr int kSteps = 65536;
  uint8_t table[kSteps + 1];
  SrgbEncoder() {
    for (int i = 0; i <= kSteps; ++i)
      table[i] = static_cast<uint8_t>(std::lround(255.0f * linearToSrgb(static_cast<float>(i) / kSteps)));
  }
};

const SrgbEncoder kSrgb;

}  // namespace

void SensorModel::srgbIndices(int n, const float radiance[3][Pixels::kMax], const float theta[Pixels::kMax],
                              float theta_max, const int32_t sums[3][Pixels::kMax],
                              int32_t index[3][Pixels::kMax]) const {
  static_assert(SrgbEncoder::kSteps == kSrgbSteps && kSrgbSteps == 65536);
  sensor::Constants k;
  k.exposure = exposure;
  k.vignetting = vignetting;
  k.inv_full_well = 1.0f / full_well;
  k.read_variance = read_noise * read_noise;
  k.inv_theta_max = theta_max > 0.0f ? 1.0f / theta_max : 0.0f;
  k.noise = noise;
  HWY_DYNAMIC_DISPATCH(SrgbIndices)(k, n, radiance, theta, sums, index);
}

void SensorModel::expose(const Eigen::Vector3f& radiance, float theta, float theta_max,
                         const uint64_t noise_draws[3], uint8_t rgb[3]) const {
  float L[3][Pixels::kMax] = {}, t[Pixels::kMax] = {theta};
  int32_t sums[3][Pixels::kMax] = {};
  for (int c = 0; c < 3; ++c) {
    L[c][0] = radiance[c];
    sums[c][0] = sensor::byteSum(noise_draws[c]);
  }
  int32_t index[3][Pixels::kMax];
  srgbIndices(1, L, t, theta_max, sums, index);
  for (int c = 0; c < 3; ++c) rgb[c] = kSrgb.table[index[c][0]];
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

void SensorModel::exposePixels(float theta_max, uint64_t noise_prefix, Pixels* p) const {
  const int n = p->count;
  int32_t sums[3][Pixels::kMax] = {};
  if (noise) HWY_DYNAMIC_DISPATCH(NoiseSums)(noise_prefix, n, p->index, sums);
  int32_t index[3][Pixels::kMax];
  srgbIndices(n, p->radiance, p->theta, theta_max, sums, index);
  for (int k = 0; k < n; ++k) {
    p->bgr[k][0] = kSrgb.table[index[2][k]];
    p->bgr[k][1] = kSrgb.table[index[1][k]];
    p->bgr[k][2] = kSrgb.table[index[0][k]];
  }
}

}  // namespace vilivo::sim
#endif  // HWY_ONCE
