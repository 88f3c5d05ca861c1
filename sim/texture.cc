#include "sim/texture.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <emmintrin.h>

namespace vilivo::sim {

float srgbToLinear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

MipTexture::MipTexture(const TextureImage& image) {
  float to_linear[256];
  for (int i = 0; i < 256; ++i) to_linear[i] = srgbToLinear(i / 255.0f);
  const auto encode = [](float v) {
    return static_cast<uint16_t>(std::lround(65535.0f * std::clamp(v, 0.0f, 1.0f)));
  };
  // Linear copy of the current level, from which the next is averaged.
  int w = image.width, h = image.height;
  std::vector<std::array<float, 3>> linear(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < linear.size(); ++i)
    for (int c = 0; c < 3; ++c) linear[i][c] = to_linear[image.pixels[i * image.channels + c]];
  for (;;) {
    Level level;
    level.width = w;
    level.height = h;
    level.repeat_mask_x = (w & (w - 1)) == 0 ? w - 1 : -1;
    level.repeat_mask_y = (h & (h - 1)) == 0 ? h - 1 : -1;
    level.tiles_x = (w + 3) / 4;
    level.texels.assign(static_cast<size_t>(level.tiles_x) * ((h + 3) / 4) * 16, {0, 0, 0, 0});
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto& t = linear[static_cast<size_t>(y) * w + x];
        level.texels[level.index(x, y)] = {encode(t[0]), encode(t[1]), encode(t[2]), 0};
      }
    levels_.push_back(std::move(level));
    if (w == 1 && h == 1) break;
    // Each level halves the previous one (rounding down, at least 1), averaging the 2x2 (or, at
    // an odd edge, the 1x2 / 2x1) texels that fall into each texel.
    const int nw = std::max(1, w / 2), nh = std::max(1, h / 2);
    const int sx = w > 1 ? 2 : 1, sy = h > 1 ? 2 : 1;
    std::vector<std::array<float, 3>> next(static_cast<size_t>(nw) * nh);
    for (int y = 0; y < nh; ++y)
      for (int x = 0; x < nw; ++x) {
        std::array<float, 3> sum{0, 0, 0};
        for (int dy = 0; dy < sy; ++dy)
          for (int dx = 0; dx < sx; ++dx) {
            const auto& t = linear[static_cast<size_t>(y * sy + dy) * w + x * sx + dx];
            for (int c = 0; c < 3; ++c) sum[c] += t[c];
          }
        for (int c = 0; c < 3; ++c) sum[c] /= static_cast<float>(sx * sy);
        next[static_cast<size_t>(y) * nw + x] = sum;
      }
    linear.swap(next);
    w = nw;
    h = nh;
  }
}

struct MipTexture::Rgba {
  __m128 v;
};

namespace {

// floor() without a library call (x86-64 without SSE4.1 has no rounding instruction); exact for
// |x| < 2^31.
inline float fastFloor(float x) {
  const float t = static_cast<float>(static_cast<int>(x));
  return t - static_cast<float>(t > x);
}

// The texel that index i stands for under the wrap mode, for any i.
inline int wrapIndex(int i, int n, WrapMode mode) {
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

// The texels that indices i and i + 1 stand for; `repeat_mask` is n - 1 where n is a power of
// two (repeating is then a mask, also for negative indices: two's complement), else -1.
inline void wrapPair(int i, int n, int repeat_mask, WrapMode mode, int* a, int* b) {
  if (mode == WrapMode::kRepeat && repeat_mask >= 0) {
    *a = i & repeat_mask;
    *b = (i + 1) & repeat_mask;
  } else {
    *a = wrapIndex(i, n, mode);
    *b = wrapIndex(i + 1, n, mode);
  }
}

// The same point of the texture with a coordinate of small magnitude: repeat has period 1,
// mirrored repeat period 2; clamping needs no more than [-1, 2].
// Floats of 2^23 and more are whole (and even, from 2^24), so they reduce to 0; so does NaN.
inline float reduceCoordinate(float u, WrapMode mode) {
  constexpr float kWhole = 8388608.0f;
  switch (mode) {
    case WrapMode::kClampToEdge:
      return u >= -1.0f ? std::min(u, 2.0f) : -1.0f;  // NaN too
    case WrapMode::kMirroredRepeat:
      if (!(std::abs(u) < kWhole)) return 0.0f;
      return u - 2.0f * fastFloor(0.5f * u);
    case WrapMode::kRepeat:
    default:
      if (!(std::abs(u) < kWhole)) return 0.0f;
      return u - fastFloor(u);
  }
}

inline Eigen::Vector3f toVector(__m128 v) {
  alignas(16) float f[4];
  _mm_store_ps(f, _mm_mul_ps(v, _mm_set1_ps(1.0f / 65535.0f)));
  return {f[0], f[1], f[2]};
}

inline __m128 loadTexel(const std::array<uint16_t, 4>& t) {
  const __m128i q = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(t.data()));
  return _mm_cvtepi32_ps(_mm_unpacklo_epi16(q, _mm_setzero_si128()));
}

// log2(x) for normal positive x to within 1.1e-3 (a level of detail needs no better): the
// exponent, and a cubic for the mantissa in [1, 2). A pure function of x, as std::log2, at a
// fraction of its cost.
inline float fastLog2(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const float e = static_cast<float>(static_cast<int>(bits >> 23) - 127);
  bits = (bits & 0x007fffffu) | 0x3f800000u;
  float m;
  std::memcpy(&m, &bits, sizeof m);
  const float t = m - 1.0f;
  // Least-squares fit of log2(1 + t) on [0, 1], exact at both ends.
  return e + t * (1.4208645f + t * (-0.5772507f + t * 0.1563862f));
}

}  // namespace

Eigen::Vector3f MipTexture::bilinear(int level, const Eigen::Vector2f& uv, WrapMode wrap_s,
                                     WrapMode wrap_t) const {
  return toVector(bilinearReduced(level, reduceCoordinate(uv.x(), wrap_s),
                                  reduceCoordinate(uv.y(), wrap_t), wrap_s, wrap_t)
                      .v);
}

// uv within a few periods of [0, 1): the texel indices stay far from overflow.
MipTexture::Rgba MipTexture::bilinearReduced(int level, float u, float v, WrapMode wrap_s,
                                             WrapMode wrap_t) const {
  const Level& L = levels_[level];
  // Texel centres sit at half-integer coordinates.
  const float x = u * static_cast<float>(L.width) - 0.5f, y = v * static_cast<float>(L.height) - 0.5f;
  const float fx0 = fastFloor(x), fy0 = fastFloor(y);
  const float ax = x - fx0, ay = y - fy0;
  const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);
  int xa, xb, ya, yb;
  wrapPair(x0, L.width, L.repeat_mask_x, wrap_s, &xa, &xb);
  wrapPair(y0, L.height, L.repeat_mask_y, wrap_t, &ya, &yb);
  const auto* t = L.texels.data();
  const __m128 top = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(1.0f - ax), loadTexel(t[L.index(xa, ya)])),
                                _mm_mul_ps(_mm_set1_ps(ax), loadTexel(t[L.index(xb, ya)])));
  const __m128 bottom = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(1.0f - ax), loadTexel(t[L.index(xa, yb)])),
                                   _mm_mul_ps(_mm_set1_ps(ax), loadTexel(t[L.index(xb, yb)])));
  return {_mm_add_ps(_mm_mul_ps(_mm_set1_ps(1.0f - ay), top), _mm_mul_ps(_mm_set1_ps(ay), bottom))};
}

MipTexture::Rgba MipTexture::trilinear(float lod, float u, float v, WrapMode s, WrapMode t) const {
  const float max_level = static_cast<float>(levels_.size() - 1);
  lod = std::clamp(lod, 0.0f, max_level);
  const int l0 = static_cast<int>(lod);
  const float f = lod - l0;
  const Rgba a = bilinearReduced(l0, u, v, s, t);
  // Below 1/512 the second level changes no 8-bit value.
  if (f < 1.0f / 512.0f || l0 + 1 >= levels()) return a;
  const Rgba b = bilinearReduced(l0 + 1, u, v, s, t);
  return {_mm_add_ps(a.v, _mm_mul_ps(_mm_set1_ps(f), _mm_sub_ps(b.v, a.v)))};
}

Eigen::Vector3f MipTexture::sample(const Eigen::Vector2f& uv_in, const Eigen::Vector2f& duv_dx,
                                   const Eigen::Vector2f& duv_dy, WrapMode wrap_s,
                                   WrapMode wrap_t) const {
  const float u = reduceCoordinate(uv_in.x(), wrap_s), v = reduceCoordinate(uv_in.y(), wrap_t);
  const float W = static_cast<float>(width()), H = static_cast<float>(height());
  // The footprint's axes in texels of level 0, by their squared lengths.
  const float ax_u = duv_dx.x() * W, ax_v = duv_dx.y() * H;
  const float ay_u = duv_dy.x() * W, ay_v = duv_dy.y() * H;
  const float lx2 = ax_u * ax_u + ax_v * ax_v, ly2 = ay_u * ay_u + ay_v * ay_v;
  if (!(lx2 <= std::numeric_limits<float>::max()) || !(ly2 <= std::numeric_limits<float>::max()))
    return toVector(trilinear(static_cast<float>(levels() - 1), u, v, wrap_s, wrap_t).v);
  const bool x_major = lx2 >= ly2;
  const float major2 = x_major ? lx2 : ly2;
  const float minor2 = x_major ? ly2 : lx2;
  if (major2 <= 1e-24f) return toVector(trilinear(0.0f, u, v, wrap_s, wrap_t).v);
  // As many taps along the major axis as it is times longer than the minor one, rounded, at
  // most kMaxAnisotropy; each tap filters isotropically over the larger of the minor axis and
  // its share of the major one, so the footprint is covered and never under-filtered.
  static_assert(kMaxAnisotropy == 4, "the tap thresholds below are for four taps");
  const int taps = 1 + (major2 > 2.25f * minor2) + (major2 > 6.25f * minor2) + (major2 > 12.25f * minor2);
  constexpr float kInvTaps2[5] = {0.0f, 1.0f, 1.0f / 4, 1.0f / 9, 1.0f / 16};
  const float lod = 0.5f * fastLog2(std::max({minor2, major2 * kInvTaps2[taps], 1e-16f}));
  if (taps == 1) return toVector(trilinear(lod, u, v, wrap_s, wrap_t).v);
  Eigen::Vector2f major_uv = x_major ? duv_dx : duv_dy;
  // Beyond a period the taps land on the coarsest levels anyway; keep them near uv.
  if (major_uv.squaredNorm() > 1.0f) major_uv.normalize();
  // Tap i at (i + 0.5) / taps - 0.5 of the major axis: spread evenly over its length.
  constexpr float kOffset[5][4] = {{0, 0, 0, 0},
                                   {0, 0, 0, 0},
                                   {-0.25f, 0.25f, 0, 0},
                                   {-1.0f / 3, 0.0f, 1.0f / 3, 0},
                                   {-0.375f, -0.125f, 0.125f, 0.375f}};
  constexpr float kInvTaps[5] = {0.0f, 1.0f, 1.0f / 2, 1.0f / 3, 1.0f / 4};
  __m128 sum = _mm_setzero_ps();
  for (int i = 0; i < taps; ++i) {
    const float s = kOffset[taps][i];
    sum = _mm_add_ps(sum, trilinear(lod, u + s * major_uv.x(), v + s * major_uv.y(), wrap_s, wrap_t).v);
  }
  return toVector(_mm_mul_ps(sum, _mm_set1_ps(kInvTaps[taps])));
}

}  // namespace vilivo::sim
