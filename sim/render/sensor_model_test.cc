#include "sim/render/sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "vilivo/core/simd.h"
#include "vilivo/core/counter_rng.h"

namespace vilivo::sim {
namespace {

SensorModel noiseless(float exposure, float vignetting) {
  SensorModel s;
  s.noise = false;
  s.exposure = exposure;
  s.vignetting = vignetting;
  return s;
}

TEST(SensorModelTest, NoiselessExposureIsSrgbOfTheSignal) {
  const SensorModel s = noiseless(2.0f, 0.0f);
  const uint64_t draws[3] = {0, 0, 0};
  uint8_t rgb[3];
  s.expose(Eigen::Vector3f(0.1f, 0.25f, 0.6f), 0.0f, 1.0f, draws, rgb);
  EXPECT_EQ(rgb[0], static_cast<uint8_t>(std::lround(255 * linearToSrgb(0.2f))));
  EXPECT_EQ(rgb[1], static_cast<uint8_t>(std::lround(255 * linearToSrgb(0.5f))));
  EXPECT_EQ(rgb[2], 255);  // clipped
}

TEST(SensorModelTest, VignettingDarkensTheEdge) {
  const SensorModel s = noiseless(1.0f, 0.4f);
  const uint64_t draws[3] = {0, 0, 0};
  uint8_t centre[3], edge[3];
  s.expose(Eigen::Vector3f::Constant(0.5f), 0.0f, 1.6f, draws, centre);
  s.expose(Eigen::Vector3f::Constant(0.5f), 1.6f, 1.6f, draws, edge);
  EXPECT_EQ(edge[0], static_cast<uint8_t>(std::lround(255 * linearToSrgb(0.3f))));
  EXPECT_GT(centre[0], edge[0]);
}

// The 8-bit value of every 1/65536 step of the signal is round(255 sRGB(s)).
TEST(SensorModelTest, QuantisationIsExactAtEveryStep) {
  const SensorModel s = noiseless(1.0f, 0.0f);
  const uint64_t draws[3] = {0, 0, 0};
  int differing = 0;
  for (int i = 0; i <= 65536; ++i) {
    const float v = static_cast<float>(i) / 65536.0f;
    uint8_t rgb[3];
    s.expose(Eigen::Vector3f::Constant(v), 0.0f, 1.0f, draws, rgb);
    const auto expected = static_cast<uint8_t>(std::lround(255.0f * linearToSrgb(v)));
    differing += rgb[0] != expected || rgb[1] != expected || rgb[2] != expected;
  }
  EXPECT_EQ(differing, 0);
}

// The spread of the noise matches the model: sigma^2 = signal / full_well + read_noise^2.
TEST(SensorModelTest, NoiseHasTheModelledSpread) {
  SensorModel s;
  s.vignetting = 0.0f;
  s.full_well = 2000.0f;
  s.read_noise = 0.01f;
  const float signal = 0.3f;
  double sum = 0, sum2 = 0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const CounterRng r(3, RandomStream::kSensorNoise, 0, 0, i);
    const uint64_t draws[3] = {r.at(0), r.at(1), r.at(2)};
    uint8_t rgb[3];
    s.expose(Eigen::Vector3f::Constant(signal), 0.0f, 1.0f, draws, rgb);
    const double lin = srgbToLinear(rgb[0] / 255.0f);
    sum += lin;
    sum2 += lin * lin;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const double expected = std::sqrt(signal / 2000.0 + 0.01 * 0.01);
  EXPECT_NEAR(mean, signal, 0.003);
  EXPECT_NEAR(sd, expected, 0.1 * expected);
}

// The renderers call exposePixel, which computes the three channels together; it must give the
// bytes of expose() with the pixel's own draws, over the whole range of signals, with and
// without noise.
TEST(SensorModelTest, ExposePixelMatchesExposeBitForBit) {
  for (const bool noise : {true, false}) {
    SensorModel s;
    s.noise = noise;
    s.exposure = 1.3f;
    const uint64_t prefix = SensorModel::noisePrefix(11, 7, 2);
    CounterRng values(5, RandomStream::kSensorNoise);
    int differing = 0;
    for (uint64_t pixel = 0; pixel < 20000; ++pixel) {
      const Eigen::Vector3f radiance(values.uniform() * 1.2, values.uniform() * 0.01, values.uniform());
      const float theta = static_cast<float>(values.uniform() * 1.66);
      uint64_t draws[3];
      SensorModel::noiseDraws(prefix, pixel, draws);
      uint8_t rgb[3], bgr[3];
      s.expose(radiance, theta, 1.66f, draws, rgb);
      s.exposePixel(radiance, theta, 1.66f, prefix, pixel, bgr);
      differing += rgb[0] != bgr[2] || rgb[1] != bgr[1] || rgb[2] != bgr[0];
    }
    EXPECT_EQ(differing, 0) << "noise " << noise;
  }
}

// The Embree renderer exposes a packet of pixels at once: each must get exposePixel()'s bytes,
// at its own place, with its own noise key, however many the packet holds, on every SIMD target
// (against exposePixel() on the scalar one), with and without noise.
TEST(SensorModelTest, ExposePixelsIsExposePixelPixelByPixel) {
  const SimdTarget scalar = supportedSimdTargets().back();
  forEachSimdTarget([&](const SimdTarget& target) {
    for (const bool noise : {true, false}) {
      SensorModel s;
      s.exposure = 1.3f;
      s.noise = noise;
      const uint64_t prefix = SensorModel::noisePrefix(11, 7, 2);
      CounterRng values(6, RandomStream::kSensorNoise);
      int differing = 0;
      for (int round = 0; round < 64; ++round) {
        const int count = 1 + round % SensorModel::Pixels::kMax;
        SensorModel::Pixels p;
        uint8_t packet[SensorModel::Pixels::kMax][3] = {}, single[3];
        for (int k = 0; k < count; ++k) {
          for (int c = 0; c < 3; ++c) p.radiance[c][k] = static_cast<float>(1.2 * values.uniform() - 0.1);
          p.theta[k] = static_cast<float>(values.uniform() * 1.66);
          p.index[k] = static_cast<uint64_t>(values.uniform() * 1e6);
          p.bgr[k] = packet[k];
        }
        p.count = count;
        s.exposePixels(1.66f, prefix, &p);
        const ScopedSimdTarget on_scalar(scalar);
        for (int k = 0; k < count; ++k) {
          s.exposePixel({p.radiance[0][k], p.radiance[1][k], p.radiance[2][k]}, p.theta[k], 1.66f, prefix,
                        p.index[k], single);
          differing += single[0] != packet[k][0] || single[1] != packet[k][1] || single[2] != packet[k][2];
        }
      }
      EXPECT_EQ(differing, 0) << target.name << ", noise " << noise;
    }
  });
}

}  // namespace
}  // namespace vilivo::sim
