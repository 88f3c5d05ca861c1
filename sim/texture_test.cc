#include "sim/texture.h"

#include <gtest/gtest.h>

#include "sim/test_scenes.h"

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

}  // namespace
}  // namespace vilivo::sim
