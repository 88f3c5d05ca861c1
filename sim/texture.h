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
  // Texels are stored in linear light as 16-bit fixed point, four per texel (R, G, B, unused):
  // half the memory of floats, which matters because lookups are bound by cache misses, and one
  // SSE2 load and conversion per texel instead of three table lookups. The pyramid's levels are
  // averaged in linear light. 16 bits resolve the darkest step of 8-bit sRGB 20 times over.
  // Each level is stored in tiles of 4 x 4 texels (128 bytes, the pair of cache lines that the
  // hardware fetches together), so that a bilinear lookup and its neighbours' mostly stay in one.
  struct Level {
    int width = 0, height = 0;
    int repeat_mask_x = -1, repeat_mask_y = -1;  // size - 1 where the size is a power of two
    int tiles_x = 0;
    std::vector<std::array<uint16_t, 4>> texels;
    size_t index(int x, int y) const {
      return (static_cast<size_t>(y >> 2) * tiles_x + (x >> 2)) * 16 + ((y & 3) << 2) + (x & 3);
    }
  };
  // The filtered colour as four floats (R, G, B, unused) in units of 1/65535.
  struct Rgba;
  Rgba trilinear(float lod, float u, float v, WrapMode s, WrapMode t) const;
  Rgba bilinearReduced(int level, float u, float v, WrapMode s, WrapMode t) const;

  std::vector<Level> levels_;
};

// sRGB transfer functions on [0, 1].
float srgbToLinear(float v);
float linearToSrgb(float v);

}  // namespace vilivo::sim
