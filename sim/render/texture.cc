#include "sim/render/texture.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <emmintrin.h>

#include "vilivo/core/avx512.h"
#include "sim/render/sse.h"
#include "vilivo/core/error.h"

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
    return static_cast<uint16_t>(std::lround(kTexelOne * std::clamp(v, 0.0f, 1.0f)));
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
    level.row_stride = (w + 3) / 4 * 16;
    const size_t size = static_cast<size_t>(level.row_stride) * ((h + 3) / 4);
    VILIVO_CHECK_MSG(texels_.size() + size < (1u << 31), "texture '" << image.name << "' of "
                     << image.width << " x " << image.height << " texels: at most 2^31 with its mip levels");
    level.offset = static_cast<int>(texels_.size());
    texels_.resize(texels_.size() + size, {0, 0, 0, 0});
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto& t = linear[static_cast<size_t>(y) * w + x];
        texels_[level.index(x, y)] = {encode(t[0]), encode(t[1]), encode(t[2]), 0};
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

namespace {

inline __m128i loadTexel(const std::array<uint16_t, 4>& t) {
  return _mm_loadl_epi64(reinterpret_cast<const __m128i*>(t.data()));
}

// Lane k of a lookup: texels (x, y) and (x + 1, y) interpolated along x in 16-bit integers
// (pmaddwd: t0 * (1 - ax) + t1 * ax with 15-bit weights, exact in 32 bits), the same for row
// y + 1, then the two rows blended along y in float with the lane's weight folded in.
template <int k>
inline __m128 lookupLane(const std::array<uint16_t, 4>* texels, const int* const index[4], __m128i x_weights,
                         __m128 top, __m128 bottom) {
  const __m128i w = _mm_shuffle_epi32(x_weights, _MM_SHUFFLE(k, k, k, k));
  const __m128i t = _mm_madd_epi16(_mm_unpacklo_epi16(loadTexel(texels[index[0][k]]), loadTexel(texels[index[1][k]])), w);
  const __m128i b = _mm_madd_epi16(_mm_unpacklo_epi16(loadTexel(texels[index[2][k]]), loadTexel(texels[index[3][k]])), w);
  return _mm_add_ps(_mm_mul_ps(_mm_cvtepi32_ps(t), _mm_shuffle_ps(top, top, _MM_SHUFFLE(k, k, k, k))),
                    _mm_mul_ps(_mm_cvtepi32_ps(b), _mm_shuffle_ps(bottom, bottom, _MM_SHUFFLE(k, k, k, k))));
}

// a * b in each 32-bit lane, for products below 2^32 (SSE2 multiplies only even lanes).
inline __m128i mul32(__m128i a, __m128i b) {
  const __m128i even = _mm_mul_epu32(a, b);
  const __m128i odd = _mm_mul_epu32(_mm_srli_epi64(a, 32), _mm_srli_epi64(b, 32));
  return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                            _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
}

// floor(x) as float and as int, for |x| < 2^31.
inline void floorPs(__m128 x, __m128* f, __m128i* i) {
  const __m128i t = _mm_cvttps_epi32(x);
  const __m128 tf = _mm_cvtepi32_ps(t);
  const __m128 up = _mm_cmpgt_ps(tf, x);  // truncated towards zero from below
  *i = _mm_add_epi32(t, _mm_castps_si128(up));  // -1 there
  *f = _mm_sub_ps(tf, _mm_and_ps(up, _mm_set1_ps(1.0f)));
}

// The texels that lattice indices i and i + 1 stand for along an axis of n[k] texels, lane by
// lane. Repeating a power-of-two size is a mask (also for negative indices: two's complement).
inline void wrapPair(__m128i i, __m128i n, WrapMode mode, __m128i* a, __m128i* b) {
  const __m128i one = _mm_set1_epi32(1);
  const __m128i i1 = _mm_add_epi32(i, one);
  const __m128i mask = _mm_sub_epi32(n, one);
  const bool powers_of_two = _mm_movemask_epi8(_mm_cmpeq_epi32(_mm_and_si128(n, mask), _mm_setzero_si128())) == 0xffff;
  if (mode == WrapMode::kRepeat && powers_of_two) {
    *a = _mm_and_si128(i, mask);
    *b = _mm_and_si128(i1, mask);
    return;
  }
  alignas(16) int ia[4], ib[4], size[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(ia), i);
  _mm_store_si128(reinterpret_cast<__m128i*>(size), n);
  for (int k = 0; k < 4; ++k) {
    ib[k] = wrapTexelIndex(ia[k] + 1, size[k], mode);
    ia[k] = wrapTexelIndex(ia[k], size[k], mode);
  }
  *a = _mm_load_si128(reinterpret_cast<const __m128i*>(ia));
  *b = _mm_load_si128(reinterpret_cast<const __m128i*>(ib));
}

// The same point of the texture with a coordinate of small magnitude, four lanes at a time:
// repeat has period 1, mirrored repeat period 2; clamping needs no more than [-1, 2]. Floats of
// 2^23 and more are whole (and even, from 2^24), so they reduce to 0; so does NaN.
inline __m128 reduceCoordinate4(__m128 u, WrapMode mode) {
  if (mode == WrapMode::kClampToEdge)  // max() takes its second operand for NaN: -1
    return _mm_min_ps(_mm_max_ps(u, _mm_set1_ps(-1.0f)), _mm_set1_ps(2.0f));
  const __m128 abs_u = _mm_andnot_ps(_mm_set1_ps(-0.0f), u);
  const __m128 ok = _mm_cmplt_ps(abs_u, _mm_set1_ps(8388608.0f));  // false for NaN
  __m128 f;
  __m128i i;
  if (mode == WrapMode::kMirroredRepeat) {
    floorPs(_mm_mul_ps(_mm_set1_ps(0.5f), _mm_and_ps(ok, u)), &f, &i);
    return _mm_and_ps(ok, _mm_sub_ps(u, _mm_mul_ps(_mm_set1_ps(2.0f), f)));
  }
  floorPs(_mm_and_ps(ok, u), &f, &i);
  return _mm_and_ps(ok, _mm_sub_ps(u, f));
}

// log2(x) for normal positive x to within 1.1e-3 (a level of detail needs no better), four
// lanes at a time: the exponent, and a cubic for the mantissa in [1, 2), the least-squares fit
// of log2(1 + t) on [0, 1], exact at both ends.
inline __m128 fastLog2(__m128 x) {
  const __m128i bits = _mm_castps_si128(x);
  const __m128 e = _mm_cvtepi32_ps(_mm_sub_epi32(_mm_srli_epi32(bits, 23), _mm_set1_epi32(127)));
  const __m128 m = _mm_castsi128_ps(
      _mm_or_si128(_mm_and_si128(bits, _mm_set1_epi32(0x007fffff)), _mm_set1_epi32(0x3f800000)));
  const __m128 t = _mm_sub_ps(m, _mm_set1_ps(1.0f));
  __m128 p = _mm_add_ps(_mm_set1_ps(-0.5772507f), _mm_mul_ps(t, _mm_set1_ps(0.1563862f)));
  p = _mm_add_ps(_mm_set1_ps(1.4208645f), _mm_mul_ps(t, p));
  return _mm_add_ps(e, _mm_mul_ps(t, p));
}

inline int horizontalMax(__m128i v) {
  alignas(16) int a[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(a), v);
  return std::max(std::max(a[0], a[1]), std::max(a[2], a[3]));
}

}  // namespace

// Lane k's level l has max(1, floor(size / 2^l)) texels a side (Level's sizes, computed here
// in registers), its texel indices and weights are computed four lanes at a time, and its four
// texels are then loaded, weighted and added one lane after the other.
void MipTexture::address4(__m128i level, __m128 u, __m128 v, __m128 weight, WrapMode wrap_s,
                          WrapMode wrap_t, int g, Lookup16* out) const {
  const __m128 one = _mm_set1_ps(1.0f);
  // 2^-level, exactly, from the exponent bits.
  const __m128 scale = _mm_castsi128_ps(_mm_slli_epi32(_mm_sub_epi32(_mm_set1_epi32(127), level), 23));
  // Positive: truncation is the floor.
  const auto size = [&](int level0) {
    const __m128i t = _mm_cvttps_epi32(_mm_mul_ps(_mm_set1_ps(static_cast<float>(level0)), scale));
    return _mm_max_ps(_mm_cvtepi32_ps(t), one);
  };
  const __m128 W = size(levels_[0].width), H = size(levels_[0].height);
  const __m128i w = _mm_cvttps_epi32(W), h = _mm_cvttps_epi32(H);
  // Texel centres sit at half-integer coordinates.
  const __m128 half = _mm_set1_ps(0.5f);
  const __m128 x = _mm_sub_ps(_mm_mul_ps(u, W), half), y = _mm_sub_ps(_mm_mul_ps(v, H), half);
  __m128 fx, fy;
  __m128i ix, iy;
  floorPs(x, &fx, &ix);
  floorPs(y, &fy, &iy);
  const __m128 ax = _mm_sub_ps(x, fx), ay = _mm_sub_ps(y, fy);
  __m128i xa, xb, ya, yb;
  wrapPair(ix, w, wrap_s, &xa, &xb);
  wrapPair(iy, h, wrap_t, &ya, &yb);
  // Level::index(), four lanes at a time.
  alignas(16) int lv[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(lv), level);
  const __m128i offset = _mm_set_epi32(levels_[lv[3]].offset, levels_[lv[2]].offset,
                                       levels_[lv[1]].offset, levels_[lv[0]].offset);
  const __m128i three = _mm_set1_epi32(3);
  const __m128i stride = _mm_slli_epi32(_mm_srai_epi32(_mm_add_epi32(w, three), 2), 4);
  const auto column = [&](__m128i c) {
    return _mm_add_epi32(_mm_slli_epi32(_mm_srai_epi32(c, 2), 4), _mm_and_si128(c, three));
  };
  const auto row = [&](__m128i r) {
    return _mm_add_epi32(_mm_add_epi32(offset, mul32(_mm_srai_epi32(r, 2), stride)),
                         _mm_slli_epi32(_mm_and_si128(r, three), 2));
  };
  const __m128i ca = column(xa), cb = column(xb), ra = row(ya), rb = row(yb);
  const int l = 4 * g;
  _mm_store_si128(reinterpret_cast<__m128i*>(out->index[0] + l), _mm_add_epi32(ra, ca));
  _mm_store_si128(reinterpret_cast<__m128i*>(out->index[1] + l), _mm_add_epi32(ra, cb));
  _mm_store_si128(reinterpret_cast<__m128i*>(out->index[2] + l), _mm_add_epi32(rb, ca));
  _mm_store_si128(reinterpret_cast<__m128i*>(out->index[3] + l), _mm_add_epi32(rb, cb));
  // Weights along x as 15-bit integers, (1 - ax, ax) in the two 16-bit halves of each lane;
  // along y in float, with the lane's weight and the scale of the x weights folded in.
  const __m128i wx1 = _mm_cvtps_epi32(_mm_mul_ps(ax, _mm_set1_ps(kTexelOne)));
  const __m128i wx0 = _mm_sub_epi32(_mm_set1_epi32(kTexelOne), wx1);
  _mm_store_si128(reinterpret_cast<__m128i*>(out->x_weights + l), _mm_or_si128(wx0, _mm_slli_epi32(wx1, 16)));
  const __m128 scaled = _mm_mul_ps(weight, _mm_set1_ps(1.0f / kTexelOne));
  _mm_store_ps(out->top + l, _mm_mul_ps(scaled, _mm_sub_ps(one, ay)));
  _mm_store_ps(out->bottom + l, _mm_mul_ps(scaled, ay));
  const char* texels = reinterpret_cast<const char*>(texels_.data());
  for (int k = l; k < l + 4; ++k) {
    _mm_prefetch(texels + sizeof(texels_[0]) * static_cast<unsigned>(out->index[0][k]), _MM_HINT_T0);
    _mm_prefetch(texels + sizeof(texels_[0]) * static_cast<unsigned>(out->index[3][k]), _MM_HINT_T0);
  }
}

void MipTexture::accumulate4(const Lookup16& q, int g, __m128 sum[4]) const {
  const auto* texels = texels_.data();
  const int l = 4 * g;
  const int* index[4] = {q.index[0] + l, q.index[1] + l, q.index[2] + l, q.index[3] + l};
  const __m128i x_weights = _mm_load_si128(reinterpret_cast<const __m128i*>(q.x_weights + l));
  const __m128 top = _mm_load_ps(q.top + l), bottom = _mm_load_ps(q.bottom + l);
  sum[0] = _mm_add_ps(sum[0], lookupLane<0>(texels, index, x_weights, top, bottom));
  sum[1] = _mm_add_ps(sum[1], lookupLane<1>(texels, index, x_weights, top, bottom));
  sum[2] = _mm_add_ps(sum[2], lookupLane<2>(texels, index, x_weights, top, bottom));
  sum[3] = _mm_add_ps(sum[3], lookupLane<3>(texels, index, x_weights, top, bottom));
}

Eigen::Vector3f MipTexture::bilinear(int level, const Eigen::Vector2f& uv, WrapMode wrap_s,
                                     WrapMode wrap_t) const {
  __m128 sum[4] = {_mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps()};
  Lookup16 q;
  address4(_mm_set1_epi32(level), reduceCoordinate4(_mm_set1_ps(uv.x()), wrap_s),
           reduceCoordinate4(_mm_set1_ps(uv.y()), wrap_t), _mm_set1_ps(1.0f), wrap_s, wrap_t, 0, &q);
  accumulate4(q, 0, sum);
  alignas(16) float rgba[4];
  _mm_store_ps(rgba, _mm_mul_ps(sum[0], _mm_set1_ps(1.0f / kTexelOne)));
  return {rgba[0], rgba[1], rgba[2]};
}

Eigen::Vector3f MipTexture::sample(const Eigen::Vector2f& uv, const Eigen::Vector2f& duv_dx,
                                   const Eigen::Vector2f& duv_dy, WrapMode wrap_s,
                                   WrapMode wrap_t) const {
  const float lane[6] = {uv.x(), uv.y(), duv_dx.x(), duv_dx.y(), duv_dy.x(), duv_dy.y()};
  const float* const in[6] = {&lane[0], &lane[1], &lane[2], &lane[3], &lane[4], &lane[5]};  // one lane each
  Footprint16 f;
  footprint16(1, in, wrap_s, wrap_t, false, &f);
  alignas(64) float out[3][16];
  resolve16(f, out);
  return {out[0][0], out[1][0], out[2][0]};
}

void MipTexture::footprint16(int n, const float* const in[6], WrapMode wrap_s, WrapMode wrap_t,
                             bool allow_avx512, Footprint16* out) const {
  out->lanes = n;
  out->avx512 = allow_avx512 && cpuHasAvx512();
  if (out->avx512) {
    footprint16Avx512(n, in, wrap_s, wrap_t, out);
    return;
  }
  for (int g = 0; 4 * g < n; ++g) footprintGroup(g, n, in, wrap_s, wrap_t, out);
}

void MipTexture::resolve16(const Footprint16& footprint, float out[3][16]) const {
  if (footprint.avx512) {
    resolve16Avx512(footprint, out);
    return;
  }
  for (int g = 0; 4 * g < footprint.lanes; ++g) resolveGroup(g, footprint, out);
}

void MipTexture::footprintGroup(int g, int n, const float* const in[6], WrapMode wrap_s,
                                WrapMode wrap_t, Footprint16* footprint) const {
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
  __m128 lanes[6];
  for (int c = 0; c < 6; ++c) {
    if (4 * g + 4 <= n) {
      lanes[c] = _mm_loadu_ps(in[c] + 4 * g);
    } else {
      alignas(16) float padded[4];
      for (int k = 0; k < 4; ++k) padded[k] = in[c][std::min(4 * g + k, n - 1)];
      lanes[c] = _mm_load_ps(padded);
    }
  }
  const __m128 u = reduceCoordinate4(lanes[0], wrap_s);
  const __m128 v = reduceCoordinate4(lanes[1], wrap_t);
  const __m128 xu = lanes[2], xv = lanes[3];
  const __m128 yu = lanes[4], yv = lanes[5];
  // The footprint's axes in texels of level 0, by their squared lengths.
  const __m128 W = _mm_set1_ps(static_cast<float>(width())), H = _mm_set1_ps(static_cast<float>(height()));
  const __m128 ax_u = _mm_mul_ps(xu, W), ax_v = _mm_mul_ps(xv, H);
  const __m128 ay_u = _mm_mul_ps(yu, W), ay_v = _mm_mul_ps(yv, H);
  const __m128 lx2 = _mm_add_ps(_mm_mul_ps(ax_u, ax_u), _mm_mul_ps(ax_v, ax_v));
  const __m128 ly2 = _mm_add_ps(_mm_mul_ps(ay_u, ay_u), _mm_mul_ps(ay_v, ay_v));
  const __m128 max_float = _mm_set1_ps(std::numeric_limits<float>::max());
  // An infinite or undefined footprint takes the coarsest level.
  const __m128 unbounded = _mm_or_ps(_mm_cmpnle_ps(lx2, max_float), _mm_cmpnle_ps(ly2, max_float));
  const __m128 x_major = _mm_cmpge_ps(lx2, ly2);
  const __m128 major2 = select(x_major, lx2, ly2), minor2 = select(x_major, ly2, lx2);
  // A point footprint takes level 0.
  const __m128 point = _mm_andnot_ps(unbounded, _mm_cmple_ps(major2, _mm_set1_ps(1e-24f)));
  const __m128 isotropic = _mm_or_ps(unbounded, point);
  // As many taps along the major axis as it is times longer than the minor one, rounded, at
  // most kMaxAnisotropy; each tap filters isotropically over the larger of the minor axis and
  // its share of the major one, so the footprint is covered and never under-filtered.
  static_assert(kMaxAnisotropy == 4, "the tap thresholds below are for four taps");
  const __m128i more = _mm_add_epi32(
      _mm_add_epi32(_mm_castps_si128(_mm_cmpgt_ps(major2, _mm_mul_ps(_mm_set1_ps(2.25f), minor2))),
                    _mm_castps_si128(_mm_cmpgt_ps(major2, _mm_mul_ps(_mm_set1_ps(6.25f), minor2)))),
      _mm_castps_si128(_mm_cmpgt_ps(major2, _mm_mul_ps(_mm_set1_ps(12.25f), minor2))));
  const __m128i taps = select(_mm_castps_si128(isotropic), _mm_set1_epi32(1),
                              _mm_sub_epi32(_mm_set1_epi32(1), more));  // the masks are -1
  const __m128 taps_f = _mm_cvtepi32_ps(taps);
  const __m128 inv_taps = _mm_div_ps(one, taps_f);
  const float last = static_cast<float>(levels() - 1);
  __m128 lod = _mm_mul_ps(_mm_set1_ps(0.5f),
                          fastLog2(_mm_max_ps(_mm_max_ps(minor2, _mm_mul_ps(major2, _mm_mul_ps(inv_taps, inv_taps))),
                                              _mm_set1_ps(1e-16f))));
  lod = select(unbounded, _mm_set1_ps(last), select(point, zero, lod));
  lod = _mm_min_ps(_mm_max_ps(lod, zero), _mm_set1_ps(last));
  const __m128i l0 = _mm_cvttps_epi32(lod);
  const __m128 f = _mm_sub_ps(lod, _mm_cvtepi32_ps(l0));
  // Trilinear: level floor(lod) and the next, blended by lod's fraction (below 1/512 the second
  // level changes no 8-bit value).
  const __m128 two_levels = _mm_and_ps(_mm_cmpge_ps(f, _mm_set1_ps(1.0f / 512.0f)),
                                       _mm_cmplt_ps(lod, _mm_set1_ps(static_cast<float>(levels() - 1))));
  const __m128 w0 = select(two_levels, _mm_sub_ps(one, f), one), w1 = _mm_and_ps(two_levels, f);
  const __m128i l1 = _mm_add_epi32(l0, _mm_castps_si128(_mm_and_ps(two_levels, _mm_castsi128_ps(_mm_set1_epi32(1)))));
  // The taps along the major axis, kept within a period of uv (beyond it they land on the
  // coarsest levels anyway); none where the footprint is isotropic.
  __m128 mu = _mm_andnot_ps(isotropic, select(x_major, xu, yu));
  __m128 mv = _mm_andnot_ps(isotropic, select(x_major, xv, yv));
  const __m128 n2 = _mm_add_ps(_mm_mul_ps(mu, mu), _mm_mul_ps(mv, mv));
  const __m128 long_axis = _mm_cmpgt_ps(n2, one);
  const __m128 inv_n = select(long_axis, _mm_div_ps(one, _mm_sqrt_ps(n2)), one);
  mu = _mm_mul_ps(mu, inv_n);
  mv = _mm_mul_ps(mv, inv_n);
  const int max_taps = horizontalMax(taps);
  const bool any_second = _mm_movemask_ps(two_levels) != 0;
  Lookup16* lookups = footprint->lookups;
  int& count = footprint->count[g];
  count = 0;
  for (int j = 0; j < max_taps; ++j) {
    // Tap j at (j + 0.5) / taps - 0.5 of the major axis: spread evenly over its length.
    const __m128 s = _mm_sub_ps(_mm_mul_ps(_mm_set1_ps(j + 0.5f), inv_taps), _mm_set1_ps(0.5f));
    const __m128 tu = _mm_add_ps(u, _mm_mul_ps(s, mu)), tv = _mm_add_ps(v, _mm_mul_ps(s, mv));
    const __m128 w = _mm_and_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(taps, _mm_set1_epi32(j))), inv_taps);
    address4(l0, tu, tv, _mm_mul_ps(w, w0), wrap_s, wrap_t, g, &lookups[count++]);
    if (any_second) address4(l1, tu, tv, _mm_mul_ps(w, w1), wrap_s, wrap_t, g, &lookups[count++]);
  }
}

// After all the addresses (their texels prefetched) the sums: the loads of one lookup do not wait
// for the arithmetic of the previous one.
void MipTexture::resolveGroup(int g, const Footprint16& footprint, float out[3][16]) const {
  const __m128 zero = _mm_setzero_ps();
  __m128 sum[4] = {zero, zero, zero, zero};
  for (int k = 0; k < footprint.count[g]; ++k) accumulate4(footprint.lookups[k], g, sum);
  // Back to channels by lanes, in linear RGB.
  const __m128 scale = _mm_set1_ps(1.0f / kTexelOne);
  __m128 r = _mm_mul_ps(sum[0], scale), gr = _mm_mul_ps(sum[1], scale);
  __m128 b = _mm_mul_ps(sum[2], scale), a = _mm_mul_ps(sum[3], scale);
  _MM_TRANSPOSE4_PS(r, gr, b, a);
  _mm_storeu_ps(out[0] + 4 * g, r);
  _mm_storeu_ps(out[1] + 4 * g, gr);
  _mm_storeu_ps(out[2] + 4 * g, b);
}

}  // namespace vilivo::sim
