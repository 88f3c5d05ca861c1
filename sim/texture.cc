#include "sim/texture.h"

#include <algorithm>
#include <cmath>

namespace vilivo::sim {

float srgbToLinear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

MipTexture::MipTexture(const TextureImage& image) {
  for (int i = 0; i < 256; ++i) to_linear_[i] = srgbToLinear(i / 255.0f);
  const auto encode = [](float v) {
    return static_cast<uint8_t>(std::lround(255.0f * linearToSrgb(v)));
  };
  // Linear copy of the current level, from which the next is averaged.
  int w = image.width, h = image.height;
  std::vector<std::array<float, 3>> linear(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < linear.size(); ++i)
    for (int c = 0; c < 3; ++c) linear[i][c] = to_linear_[image.pixels[i * image.channels + c]];
  for (;;) {
    Level level;
    level.width = w;
    level.height = h;
    level.texels.resize(linear.size());
    for (size_t i = 0; i < linear.size(); ++i)
      level.texels[i] = {encode(linear[i][0]), encode(linear[i][1]), encode(linear[i][2]), 255};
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

namespace {

// floor() without a library call (x86-64 without SSE4.1 has no rounding instruction); exact for
// |x| < 2^31.
inline float fastFloor(float x) {
  const float t = static_cast<float>(static_cast<int>(x));
  return t > x ? t - 1.0f : t;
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

// The same point of the texture with a coordinate of small magnitude: repeat has period 1,
// mirrored repeat period 2; clamping needs no more than [-1, 2].
inline float reduceCoordinate(float u, WrapMode mode) {
  switch (mode) {
    case WrapMode::kClampToEdge:
      return std::clamp(u, -1.0f, 2.0f);
    case WrapMode::kMirroredRepeat:
      return u - 2.0f * std::floor(0.5f * u);
    case WrapMode::kRepeat:
    default:
      return u - std::floor(u);  // any magnitude: once per sample
  }
}

}  // namespace

Eigen::Vector3f MipTexture::bilinear(int level, const Eigen::Vector2f& uv, WrapMode wrap_s,
                                     WrapMode wrap_t) const {
  return bilinearReduced(level, reduceCoordinate(uv.x(), wrap_s), reduceCoordinate(uv.y(), wrap_t),
                         wrap_s, wrap_t);
}

// uv within a few periods of [0, 1): the texel indices stay far from overflow.
Eigen::Vector3f MipTexture::bilinearReduced(int level, float u, float v, WrapMode wrap_s,
                                            WrapMode wrap_t) const {
  const Level& L = levels_[level];
  // Texel centres sit at half-integer coordinates.
  const float x = u * L.width - 0.5f, y = v * L.height - 0.5f;
  const float fx0 = fastFloor(x), fy0 = fastFloor(y);
  const float ax = x - fx0, ay = y - fy0;
  const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);
  const int xa = wrapIndex(x0, L.width, wrap_s), xb = wrapIndex(x0 + 1, L.width, wrap_s);
  const int ya = wrapIndex(y0, L.height, wrap_t), yb = wrapIndex(y0 + 1, L.height, wrap_t);
  const auto* row_a = &L.texels[static_cast<size_t>(ya) * L.width];
  const auto* row_b = &L.texels[static_cast<size_t>(yb) * L.width];
  const uint8_t* t00 = row_a[xa].data();
  const uint8_t* t10 = row_a[xb].data();
  const uint8_t* t01 = row_b[xa].data();
  const uint8_t* t11 = row_b[xb].data();
  const float w00 = (1 - ax) * (1 - ay), w10 = ax * (1 - ay), w01 = (1 - ax) * ay, w11 = ax * ay;
  const float* lin = to_linear_;
  return {w00 * lin[t00[0]] + w10 * lin[t10[0]] + w01 * lin[t01[0]] + w11 * lin[t11[0]],
          w00 * lin[t00[1]] + w10 * lin[t10[1]] + w01 * lin[t01[1]] + w11 * lin[t11[1]],
          w00 * lin[t00[2]] + w10 * lin[t10[2]] + w01 * lin[t01[2]] + w11 * lin[t11[2]]};
}

Eigen::Vector3f MipTexture::trilinear(float lod, const Eigen::Vector2f& uv, WrapMode s,
                                      WrapMode t) const {
  const float max_level = static_cast<float>(levels_.size() - 1);
  lod = std::clamp(lod, 0.0f, max_level);
  const int l0 = static_cast<int>(lod);
  const float f = lod - l0;
  const Eigen::Vector3f a = bilinearReduced(l0, uv.x(), uv.y(), s, t);
  // Below 1/512 the second level changes no 8-bit value.
  if (f < 1.0f / 512.0f || l0 + 1 >= levels()) return a;
  return a + f * (bilinearReduced(l0 + 1, uv.x(), uv.y(), s, t) - a);
}

Eigen::Vector3f MipTexture::sample(const Eigen::Vector2f& uv_in, const Eigen::Vector2f& duv_dx,
                                   const Eigen::Vector2f& duv_dy, WrapMode wrap_s,
                                   WrapMode wrap_t) const {
  const Eigen::Vector2f uv(reduceCoordinate(uv_in.x(), wrap_s), reduceCoordinate(uv_in.y(), wrap_t));
  const Eigen::Vector2f size(static_cast<float>(width()), static_cast<float>(height()));
  // The footprint's axes in texels of level 0.
  const Eigen::Vector2f ax = duv_dx.cwiseProduct(size), ay = duv_dy.cwiseProduct(size);
  const float lx = ax.norm(), ly = ay.norm();
  if (!std::isfinite(lx) || !std::isfinite(ly))
    return trilinear(static_cast<float>(levels() - 1), uv, wrap_s, wrap_t);
  const bool x_major = lx >= ly;
  const float major = x_major ? lx : ly;
  float minor = x_major ? ly : lx;
  if (major <= 1e-12f) return trilinear(0.0f, uv, wrap_s, wrap_t);
  // Footprints longer than kMaxAnisotropy times their width are blurred across to fit.
  minor = std::max(minor, major / kMaxAnisotropy);
  const int taps = std::clamp(static_cast<int>(std::ceil(major / minor - 1e-3f)), 1, kMaxAnisotropy);
  const float lod = std::log2(std::max(minor, 1e-8f));
  if (taps == 1) return trilinear(lod, uv, wrap_s, wrap_t);
  Eigen::Vector2f major_uv = x_major ? duv_dx : duv_dy;
  // Beyond a period the taps land on the coarsest levels anyway; keep them near uv.
  if (major_uv.norm() > 1.0f) major_uv.normalize();
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int i = 0; i < taps; ++i) {
    const float s = (i + 0.5f) / taps - 0.5f;  // spread over the footprint's length
    sum += trilinear(lod, uv + s * major_uv, wrap_s, wrap_t);
  }
  return sum / static_cast<float>(taps);
}

}  // namespace vilivo::sim
