// A base-colour texture filtered by the pixel footprint.
//
// A fisheye sees the ground at grazing angles: one pixel covers a long, thin ellipse of texture.
// Point sampling would alias (moire on fine asphalt, shimmering from frame to frame). The texture
// keeps a mip pyramid, built by 2x2 box filtering in linear light, and sample() takes the
// footprint as the two texture-space derivatives of the pixel (from ray differentials): it picks
// the level from the minor axis and averages up to kMaxAnisotropy trilinear taps along the major
// axis, as GPU anisotropic filtering does.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "sim/scene.h"

namespace vilivo::sim {

class MipTexture final {
 public:
  static constexpr int kMaxAnisotropy = 4;

  explicit MipTexture(const TextureImage& image);

  // Linear RGB at uv (glTF convention: (0, 0) is the top-left corner of the image) for a pixel
  // whose footprint spans duv_dx and duv_dy.
  Eigen::Vector3f sample(const Eigen::Vector2f& uv, const Eigen::Vector2f& duv_dx,
                         const Eigen::Vector2f& duv_dy, WrapMode wrap_s, WrapMode wrap_t) const;

  // Bilinear lookup in one level, linear RGB.
  Eigen::Vector3f bilinear(int level, const Eigen::Vector2f& uv, WrapMode wrap_s,
                           WrapMode wrap_t) const;

  int levels() const { return static_cast<int>(levels_.size()); }
  int width(int level = 0) const { return levels_[level].width; }
  int height(int level = 0) const { return levels_[level].height; }

 private:
  // Texels are stored as 8-bit sRGB, four bytes each (R, G, B, unused): a third of the memory of
  // linear floats, which matters because lookups are bound by cache misses. They are averaged in
  // linear light when the pyramid is built and decoded through a table at lookup.
  struct Level {
    int width = 0, height = 0;
    std::vector<std::array<uint8_t, 4>> texels;
  };
  Eigen::Vector3f trilinear(float lod, const Eigen::Vector2f& uv, WrapMode s, WrapMode t) const;
  Eigen::Vector3f bilinearReduced(int level, float u, float v, WrapMode s, WrapMode t) const;

  std::vector<Level> levels_;
  float to_linear_[256];
};

// sRGB transfer functions on [0, 1].
float srgbToLinear(float v);
float linearToSrgb(float v);

}  // namespace vilivo::sim
