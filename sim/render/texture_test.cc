#include "sim/render/texture.h"

#include <gtest/gtest.h>

#include "vilivo/core/simd.h"
#include "sim/scene/test_scenes.h"
#include "vilivo/core/counter_rng.h"

namespace vilivo::sim {
namespace {

TEST(TextureTest, PyramidAveragesInLinearLight) {
  const MipTexture t(test_scenes::checkerTexture(64, 8));
  EXPECT_EQ(t.levels(), 7);  // 64 .. 1
  EXPECT_EQ(t.width(6), 1);
  // The 1x1 level is the mean of black and white in linear light: 0.5, not sRGB grey 0.5.
  const Eigen::Vector3f top = t.bilinear(6, {0.3f, 0.7f}, WrapMode::kRepeat, WrapMode::kRepeat);
  EXPECT_NEAR(top.x(), 0.5f, 0.01f);
}

TEST(TextureTest, BilinearHitsTexelCentresExactly) {
  const MipTexture t(test_scenes::checkerTexture(8, 8));  // one texel per square
  // Texel (2, 3) is black ((2 + 3) odd), its centre at ((2.5) / 8, (3.5) / 8).
  EXPECT_NEAR(t.bilinear(0, {2.5f / 8, 3.5f / 8}, WrapMode::kRepeat, WrapMode::kRepeat).x(), 0.0f, 1e-6f);
  EXPECT_NEAR(t.bilinear(0, {3.5f / 8, 3.5f / 8}, WrapMode::kRepeat, WrapMode::kRepeat).x(), 1.0f, 1e-6f);
  // Halfway between them: the average.
  EXPECT_NEAR(t.bilinear(0, {3.0f / 8, 3.5f / 8}, WrapMode::kRepeat, WrapMode::kRepeat).x(), 0.5f, 1e-3f);
}

TEST(TextureTest, WrapModes) {
  const MipTexture t(test_scenes::checkerTexture(8, 8));
  const Eigen::Vector2f uv(2.5f / 8, 3.5f / 8);
  const auto at = [&](const Eigen::Vector2f& p, WrapMode m) { return t.bilinear(0, p, m, m).x(); };
  EXPECT_NEAR(at(uv + Eigen::Vector2f(3, -2), WrapMode::kRepeat), 0.0f, 1e-5f);
  // Mirrored: u = 1 + 0.3125 maps to 1 - 0.3125 = texel 5 of row 3: (5 + 3) even, white.
  EXPECT_NEAR(at(Eigen::Vector2f(1.0f + 2.5f / 8, 3.5f / 8), WrapMode::kMirroredRepeat), 1.0f, 1e-5f);
  // Clamped far outside: the edge texel (7, 3): even, white... (7 + 3) = 10 even.
  EXPECT_NEAR(at(Eigen::Vector2f(5.0f, 3.5f / 8), WrapMode::kClampToEdge), 1.0f, 1e-5f);
  // Huge coordinates stay finite and in range.
  const float far = at(Eigen::Vector2f(1e7f, -3e6f), WrapMode::kRepeat);
  EXPECT_GE(far, 0.0f);
  EXPECT_LE(far, 1.0f);
}

TEST(TextureTest, LargeFootprintGivesTheMean) {
  const MipTexture t(test_scenes::checkerTexture(256, 32));
  // A footprint of 40 texels by 5: anisotropic, far larger than a square.
  const Eigen::Vector3f c = t.sample({0.37f, 0.61f}, {40.0f / 256, 0.0f}, {0.0f, 5.0f / 256},
                                     WrapMode::kRepeat, WrapMode::kRepeat);
  EXPECT_NEAR(c.x(), 0.5f, 0.08f);
  // A footprint smaller than a texel keeps the detail.
  const Eigen::Vector3f d = t.sample({4.5f / 256, 4.5f / 256}, {0.1f / 256, 0}, {0, 0.1f / 256},
                                     WrapMode::kRepeat, WrapMode::kRepeat);
  EXPECT_NEAR(d.x(), 1.0f, 1e-3f);
}

// The renderer filters up to 16 footprints of a texture at once; each lane must be what sample()
// gives for it alone on the scalar target, bit for bit, whatever its neighbours and however many
// lanes there are, on every SIMD target the CPU has: footprints of one to four taps, on one or two
// levels, point-like, infinite and NaN ones, in every wrap mode, on a texture whose size is not a
// power of two (the wraps' slow path) and one whose is.
TEST(TextureTest, Footprint16IsSampleLaneByLane) {
  CounterRng rng(3, RandomStream::kSceneGeneration);
  const auto r = [&](double lo, double hi) { return static_cast<float>(lo + (hi - lo) * rng.uniform()); };
  const float kInf = std::numeric_limits<float>::infinity();
  const SimdTarget scalar = supportedSimdTargets().back();
  for (const int size : {96, 128}) {
    const MipTexture t(test_scenes::checkerTexture(size, 8));
    for (const WrapMode mode : {WrapMode::kRepeat, WrapMode::kMirroredRepeat, WrapMode::kClampToEdge}) {
      forEachSimdTarget([&](const SimdTarget& target) {
        int differing = 0;
        for (int round = 0; round < 300; ++round) {
          const int n = 1 + round % 16;
          alignas(64) float in[6][16], out[3][16];
          for (int k = 0; k < n; ++k) {
            in[0][k] = r(-3, 4);
            in[1][k] = r(-3, 4);
            const float scale = std::pow(10.0f, r(-5, 0.5));
            for (int c = 2; c < 6; ++c) in[c][k] = scale * r(-1, 1);
            if (round % 7 == k) in[2][k] = kInf;                       // grazing: the coarsest level
            if (round % 11 == k) in[2][k] = in[3][k] = in[4][k] = in[5][k] = 0;  // a point
            if (round % 13 == k) in[1][k] = std::numeric_limits<float>::quiet_NaN();
          }
          MipTexture::Footprint16 f;
          const float* const lanes[6] = {in[0], in[1], in[2], in[3], in[4], in[5]};
          t.footprint16(n, lanes, mode, mode, &f);
          t.resolve16(f, out);
          const ScopedSimdTarget on_scalar(scalar);
          for (int k = 0; k < n; ++k) {
            const Eigen::Vector3f one = t.sample({in[0][k], in[1][k]}, {in[2][k], in[3][k]},
                                                 {in[4][k], in[5][k]}, mode, mode);
            for (int c = 0; c < 3; ++c) {
              differing += !(one[c] == out[c][k]);
              EXPECT_TRUE(one[c] >= 0.0f && one[c] <= 1.0f + 1e-6f) << one[c];  // weights sum to 1, rounded
            }
          }
        }
        EXPECT_EQ(differing, 0) << "size " << size << ", wrap mode " << static_cast<int>(mode) << ", "
                                << target.name;
      });
    }
  }
}

}  // namespace
}  // namespace vilivo::sim
