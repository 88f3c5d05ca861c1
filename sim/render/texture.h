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

#include "sim/scene/scene.h"

namespace vilivo::sim {

class MipTexture final {
 public:
  static constexpr int kMaxAnisotropy = 4;

  explicit MipTexture(const TextureImage& image);

  // Linear RGB at uv (glTF convention: (0, 0) is the top-left corner of the image) for a pixel
  // whose footprint spans duv_dx and duv_dy.
  Eigen::Vector3f sample(const Eigen::Vector2f& uv, const Eigen::Vector2f& duv_dx,
                         const Eigen::Vector2f& duv_dy, WrapMode wrap_s, WrapMode wrap_t) const;

  // The filter of up to 16 points of one texture at once, in two steps, so that a caller can
  // address several batches' texels (which prefetches them) before it sums any: footprint16
  // finds the lookups of lanes 0 .. n - 1 (1 <= n <= 16; in[0..5][k] are lane k's u, v, du_dx,
  // dv_dx, du_dy, dv_dy), resolve16 sums them into out[c][k], channel c of lane k's colour.
  // Every lane gets what sample() gives it alone, bit for bit, whatever its neighbours and
  // whichever the SIMD target (vilivo/core/simd.h): a vector of lanes at a time. The lanes beyond
  // n are unread.
  struct Footprint16;
  void footprint16(int n, const float* const in[6], WrapMode wrap_s, WrapMode wrap_t, Footprint16* out) const;
  void resolve16(const Footprint16& footprint, float out[3][16]) const;
  // Bilinear lookup in one level, linear RGB.
  Eigen::Vector3f bilinear(int level, const Eigen::Vector2f& uv, WrapMode wrap_s,
                           WrapMode wrap_t) const;

  int levels() const { return static_cast<int>(levels_.size()); }
  int width(int level = 0) const { return levels_[level].width; }
  int height(int level = 0) const { return levels_[level].height; }

 private:
  friend struct TextureAccess;  // the kernels of texture.cc
  // Texels are stored in linear light as 15-bit fixed point in 16-bit words, four per texel (R,
  // G, B, unused): half the memory of floats, one 64-bit load per texel, and bilinear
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

 public:
  // The bilinear lookups of 16 lanes, each at (u, v) (within a few periods of [0, 1)) on its
  // level with its weight: the indices of each lane's four texels and their weights.
  struct Lookup16 {
    alignas(64) int index[4][16];  // texel (x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1) of each lane
    alignas(64) int32_t x_weight[2][16];  // (1 - ax, ax) as 15-bit integers
    alignas(64) float top[16];     // the rows' weights, the lane's weight and 1/kTexelOne folded in
    alignas(64) float bottom[16];
  };
  // footprint16's lookups, in groups of `group` lanes (the SIMD target's vector): lookups 0 ..
  // count[g] - 1 hold the lanes of group g (a lane of the group with fewer taps than another has
  // weight 0 in the others' lookups).
  struct Footprint16 {
    int lanes;
    int group;
    int count[16];
    Lookup16 lookups[2 * kMaxAnisotropy];  // a level or two for each tap
  };

 private:
  std::vector<Level> levels_;
  std::vector<std::array<uint16_t, 4>> texels_;
};

// The texel that index i stands for along an axis of n texels under the wrap mode, for any i.
inline int wrapTexelIndex(int i, int n, WrapMode mode) {
  if (static_cast<unsigned>(i) < static_cast<unsigned>(n)) return i;
  switch (mode) {
    case WrapMode::kClampToEdge:
      return i < 0 ? 0 : n - 1;
    case WrapMode::kMirroredRepeat: {
      int m = i % (2 * n);
      if (m < 0) m += 2 * n;
      return m < n ? m : 2 * n - 1 - m;
    }
    case WrapMode::kRepeat:
    default: {
      const int m = i % n;
      return m < 0 ? m + n : m;
    }
  }
}

// sRGB transfer functions on [0, 1].
float srgbToLinear(float v);
float linearToSrgb(float v);

}  // namespace vilivo::sim
