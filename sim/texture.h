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
#include <emmintrin.h>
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

  // sample() at four points at once, lane k of each array the k-th point, out[c][k] channel c of
  // its colour: the footprint arithmetic and the texel addressing run four points at a time.
  void sample4(const float u[4], const float v[4], const float du_dx[4], const float dv_dx[4],
               const float du_dy[4], const float dv_dy[4], WrapMode wrap_s, WrapMode wrap_t,
               float out[3][4]) const;

  // sample4() in two steps, so that a caller can address several batches' texels (which
  // prefetches them) before it sums any: footprint4 finds the lookups, resolve4 sums them.
  // sample4 is the two in a row; the same bytes either way.
  struct Footprint4;
  void footprint4(const float u[4], const float v[4], const float du_dx[4], const float dv_dx[4],
                  const float du_dy[4], const float dv_dy[4], WrapMode wrap_s, WrapMode wrap_t,
                  Footprint4* out) const;
  void resolve4(const Footprint4& footprint, float out[3][4]) const;
  // Bilinear lookup in one level, linear RGB.
  Eigen::Vector3f bilinear(int level, const Eigen::Vector2f& uv, WrapMode wrap_s,
                           WrapMode wrap_t) const;

  int levels() const { return static_cast<int>(levels_.size()); }
  int width(int level = 0) const { return levels_[level].width; }
  int height(int level = 0) const { return levels_[level].height; }

 private:
  // Texels are stored in linear light as 15-bit fixed point in 16-bit words, four per texel (R,
  // G, B, unused): half the memory of floats, one SSE2 load per texel, and bilinear
  // interpolation along x in integer multiply-adds. The pyramid's levels are averaged in linear
  // light. 15 bits resolve the darkest step of 8-bit sRGB ten times over.
  // Each level is stored in tiles of 4 x 4 texels (128 bytes, the pair of cache lines that the
  // hardware fetches together), so that a bilinear lookup and its neighbours' mostly stay in one;
  // all levels lie in one array, level after level.
  static constexpr int kTexelOne = 32767;
  struct Level {
    int width = 0, height = 0;
    int row_stride = 0;                          // texels from one row of tiles to the next
    int offset = 0;                              // of the level's first texel in texels_
    int index(int x, int y) const {
      return offset + (y >> 2) * row_stride + ((x >> 2) << 4) + ((y & 3) << 2) + (x & 3);
    }
  };
  // The bilinear lookups of four lanes, each at (u, v) (within a few periods of [0, 1)) on its
  // level with its weight: the indices of each lane's four texels and their weights.
  struct Lookup4 {
    alignas(16) int index[4][4];  // texel (x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1) of each lane
    __m128i x_weights;             // (1 - ax, ax) as 15-bit integers in each lane's 16-bit halves
    __m128 top, bottom;            // the rows' weights, the lane's weight and 1/kTexelOne folded in
  };

 public:
  struct Footprint4 {
    Lookup4 lookups[2 * kMaxAnisotropy];  // a level or two for each tap
    int count = 0;
  };

 private:
  // The lanes' Lookup4, their texels prefetched.
  void address4(__m128i level, __m128 u, __m128 v, __m128 weight, WrapMode wrap_s, WrapMode wrap_t,
                Lookup4* out) const;
  // Adds to sum[k] lane k's weighted texels; in units of 1/kTexelOne.
  void accumulate4(const Lookup4& q, __m128 sum[4]) const;

  std::vector<Level> levels_;
  std::vector<std::array<uint16_t, 4>> texels_;
};

// sRGB transfer functions on [0, 1].
float srgbToLinear(float v);
float linearToSrgb(float v);

}  // namespace vilivo::sim
