#include "sim/render/texture.h"

// The footprint filter once for every SIMD target (Highway's foreach_target): each lane's
// arithmetic is the same IEEE operations in the same order on every target, and a lane's sums
// only ever gain exact zeros from its neighbours' extra taps, so every target gives the bytes of
// the scalar one.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sim/render/texture.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include "vilivo/core/error.h"

#ifndef VILIVO_SIM_TEXTURE_ONCE
#define VILIVO_SIM_TEXTURE_ONCE
namespace vilivo::sim {

// What the kernels read of a MipTexture.
struct TextureAccess {
  using Level = MipTexture::Level;
  static constexpr int kTexelOne = MipTexture::kTexelOne;
  static const std::vector<Level>& levels(const MipTexture& t) { return t.levels_; }
  static const std::array<uint16_t, 4>* texels(const MipTexture& t) { return t.texels_.data(); }
};

}  // namespace vilivo::sim
#endif

HWY_BEFORE_NAMESPACE();
namespace vilivo::sim::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using T = TextureAccess;
using D = hn::CappedTag<float, 16>;  // a group of lanes: the vector, at most the 16 of a packet
using DI = hn::RebindToSigned<D>;
using V = hn::Vec<D>;
using VI = hn::Vec<DI>;
using M = hn::Mask<D>;

// floor(x) as float and as int, for |x| < 2^31: truncated, and one less where that went up.
HWY_INLINE void floorLanes(V x, V* f, VI* i) {
  const D d;
  const DI di;
  const VI t = hn::ConvertTo(di, x);
  const V tf = hn::ConvertTo(d, t);
  const M up = hn::Gt(tf, x);
  *i = hn::Sub(t, hn::IfThenElseZero(hn::RebindMask(di, up), hn::Set(di, 1)));
  *f = hn::Sub(tf, hn::IfThenElseZero(up, hn::Set(d, 1.0f)));
}

// The texels that lattice indices i and i + 1 stand for along an axis of n texels, lane by lane.
// Repeating a power-of-two size is a mask (also for negative indices: two's complement).
HWY_INLINE void wrapPair(VI i, VI n, WrapMode mode, VI* a, VI* b) {
  const DI di;
  const VI one = hn::Set(di, 1);
  const VI i1 = hn::Add(i, one);
  const VI mask = hn::Sub(n, one);
  if (mode == WrapMode::kRepeat && hn::AllTrue(di, hn::Eq(hn::And(n, mask), hn::Zero(di)))) {
    *a = hn::And(i, mask);
    *b = hn::And(i1, mask);
    return;
  }
  HWY_ALIGN int ia[16], ib[16], size[16];
  hn::Store(i, di, ia);
  hn::Store(n, di, size);
  for (size_t k = 0; k < hn::Lanes(di); ++k) {
    ib[k] = wrapTexelIndex(ia[k] + 1, size[k], mode);
    ia[k] = wrapTexelIndex(ia[k], size[k], mode);
  }
  *a = hn::Load(di, ia);
  *b = hn::Load(di, ib);
}

// The same point of the texture with a coordinate of small magnitude: repeat has period 1,
// mirrored repeat period 2; clamping needs no more than [-1, 2]. Floats of 2^23 and more are
// whole (and even, from 2^24), so they reduce to 0; so does NaN (-1 when clamped).
HWY_INLINE V reduceCoordinate(V u, WrapMode mode) {
  const D d;
  if (mode == WrapMode::kClampToEdge)
    return hn::Min(hn::Max(hn::IfThenElse(hn::IsNaN(u), hn::Set(d, -1.0f), u), hn::Set(d, -1.0f)), hn::Set(d, 2.0f));
  const M ok = hn::Lt(hn::Abs(u), hn::Set(d, 8388608.0f));  // false for NaN
  V f;
  VI i;
  if (mode == WrapMode::kMirroredRepeat) {
    floorLanes(hn::Mul(hn::Set(d, 0.5f), hn::IfThenElseZero(ok, u)), &f, &i);
    return hn::IfThenElseZero(ok, hn::Sub(u, hn::Mul(hn::Set(d, 2.0f), f)));
  }
  floorLanes(hn::IfThenElseZero(ok, u), &f, &i);
  return hn::IfThenElseZero(ok, hn::Sub(u, f));
}

// log2(x) for normal positive x to within 1.1e-3 (a level of detail needs no better): the
// exponent, and a cubic for the mantissa in [1, 2), the least-squares fit of log2(1 + t) on
// [0, 1], exact at both ends.
HWY_INLINE V fastLog2(V x) {
  const D d;
  const DI di;
  const VI bits = hn::BitCast(di, x);
  const V e = hn::ConvertTo(d, hn::Sub(hn::ShiftRight<23>(bits), hn::Set(di, 127)));
  const V m = hn::BitCast(d, hn::Or(hn::And(bits, hn::Set(di, 0x007fffff)), hn::Set(di, 0x3f800000)));
  const V t = hn::Sub(m, hn::Set(d, 1.0f));
  V p = hn::Add(hn::Set(d, -0.5772507f), hn::Mul(t, hn::Set(d, 0.1563862f)));
  p = hn::Add(hn::Set(d, 1.4208645f), hn::Mul(t, p));
  return hn::Add(e, hn::Mul(t, p));
}

// Lanes l .. l + lanes - 1 of *out: lane k's level has max(1, floor(size / 2^level)) texels a
// side (Level's sizes, computed here in registers); its texel indices and weights; its texels
// prefetched.
HWY_INLINE void address(const MipTexture& tex, VI level, V u, V v, V weight, WrapMode wrap_s, WrapMode wrap_t, int l,
                        MipTexture::Lookup16* out) {
  const D d;
  const DI di;
  const auto& levels = T::levels(tex);
  const V one = hn::Set(d, 1.0f);
  // 2^-level, exactly, from the exponent bits.
  const V scale = hn::BitCast(d, hn::ShiftLeft<23>(hn::Sub(hn::Set(di, 127), level)));
  // Positive: truncation is the floor.
  const auto size = [&](int level0) {
    return hn::Max(hn::ConvertTo(d, hn::ConvertTo(di, hn::Mul(hn::Set(d, static_cast<float>(level0)), scale))), one);
  };
  const V W = size(levels[0].width), H = size(levels[0].height);
  const VI w = hn::ConvertTo(di, W), h = hn::ConvertTo(di, H);
  // Texel centres sit at half-integer coordinates.
  const V half = hn::Set(d, 0.5f);
  const V x = hn::Sub(hn::Mul(u, W), half), y = hn::Sub(hn::Mul(v, H), half);
  V fx, fy;
  VI ix, iy;
  floorLanes(x, &fx, &ix);
  floorLanes(y, &fy, &iy);
  const V ax = hn::Sub(x, fx), ay = hn::Sub(y, fy);
  VI xa, xb, ya, yb;
  wrapPair(ix, w, wrap_s, &xa, &xb);
  wrapPair(iy, h, wrap_t, &ya, &yb);
  // Level::index(), a vector of lanes at a time; the levels' offsets gathered (a Level is four
  // ints, the offset the last).
  static_assert(sizeof(T::Level) == 4 * sizeof(int) && offsetof(T::Level, offset) == 3 * sizeof(int));
  const VI offset = hn::GatherIndex(di, &levels[0].offset, hn::ShiftLeft<2>(level));
  const VI three = hn::Set(di, 3);
  const VI stride = hn::ShiftLeft<4>(hn::ShiftRight<2>(hn::Add(w, three)));
  const auto column = [&](VI c) { return hn::Add(hn::ShiftLeft<4>(hn::ShiftRight<2>(c)), hn::And(c, three)); };
  const auto row = [&](VI r) {
    return hn::Add(hn::Add(offset, hn::Mul(hn::ShiftRight<2>(r), stride)), hn::ShiftLeft<2>(hn::And(r, three)));
  };
  const VI ca = column(xa), cb = column(xb), ra = row(ya), rb = row(yb);
  hn::Store(hn::Add(ra, ca), di, out->index[0] + l);
  hn::Store(hn::Add(ra, cb), di, out->index[1] + l);
  hn::Store(hn::Add(rb, ca), di, out->index[2] + l);
  hn::Store(hn::Add(rb, cb), di, out->index[3] + l);
  // Weights along x as 15-bit integers (rounded to nearest even); along y in float, with the
  // lane's weight and the scale of the x weights folded in.
  const VI wx1 = hn::NearestInt(hn::Mul(ax, hn::Set(d, static_cast<float>(T::kTexelOne))));
  hn::Store(hn::Sub(hn::Set(di, T::kTexelOne), wx1), di, out->x_weight[0] + l);
  hn::Store(wx1, di, out->x_weight[1] + l);
  const V scaled = hn::Mul(weight, hn::Set(d, 1.0f / T::kTexelOne));
  hn::Store(hn::Mul(scaled, hn::Sub(one, ay)), d, out->top + l);
  hn::Store(hn::Mul(scaled, ay), d, out->bottom + l);
  const auto* texels = T::texels(tex);
  for (size_t k = l; k < l + hn::Lanes(di); ++k) {
    hwy::Prefetch(texels + static_cast<unsigned>(out->index[0][k]));
    hwy::Prefetch(texels + static_cast<unsigned>(out->index[3][k]));
  }
}

void Footprint16(const MipTexture& tex, int n, const float* const in[6], WrapMode wrap_s, WrapMode wrap_t,
                 MipTexture::Footprint16* footprint) {
  const D d;
  const DI di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  footprint->lanes = n;
  footprint->group = lanes;
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const int levels = static_cast<int>(T::levels(tex).size());
  for (int g = 0; g * lanes < n; ++g) {
    const int l = g * lanes;
    // The group's lanes beyond n repeat lane n - 1.
    V in_lanes[6];
    for (int c = 0; c < 6; ++c) {
      if (l + lanes <= n) {
        in_lanes[c] = hn::LoadU(d, in[c] + l);
      } else {
        HWY_ALIGN float padded[16];
        for (int k = 0; k < lanes; ++k) padded[k] = in[c][std::min(l + k, n - 1)];
        in_lanes[c] = hn::Load(d, padded);
      }
    }
    const V u = reduceCoordinate(in_lanes[0], wrap_s);
    const V v = reduceCoordinate(in_lanes[1], wrap_t);
    const V xu = in_lanes[2], xv = in_lanes[3];
    const V yu = in_lanes[4], yv = in_lanes[5];
    // The footprint's axes in texels of level 0, by their squared lengths.
    const V W = hn::Set(d, static_cast<float>(tex.width())), H = hn::Set(d, static_cast<float>(tex.height()));
    const V ax_u = hn::Mul(xu, W), ax_v = hn::Mul(xv, H);
    const V ay_u = hn::Mul(yu, W), ay_v = hn::Mul(yv, H);
    const V lx2 = hn::Add(hn::Mul(ax_u, ax_u), hn::Mul(ax_v, ax_v));
    const V ly2 = hn::Add(hn::Mul(ay_u, ay_u), hn::Mul(ay_v, ay_v));
    const V max_float = hn::Set(d, std::numeric_limits<float>::max());
    // An infinite or undefined footprint takes the coarsest level.
    const M unbounded = hn::Or(hn::Not(hn::Le(lx2, max_float)), hn::Not(hn::Le(ly2, max_float)));
    const M x_major = hn::Ge(lx2, ly2);
    const V major2 = hn::IfThenElse(x_major, lx2, ly2), minor2 = hn::IfThenElse(x_major, ly2, lx2);
    // A point footprint takes level 0.
    const M point = hn::AndNot(unbounded, hn::Le(major2, hn::Set(d, 1e-24f)));
    const M isotropic = hn::Or(unbounded, point);
    // As many taps along the major axis as it is times longer than the minor one, rounded, at
    // most kMaxAnisotropy; each tap filters isotropically over the larger of the minor axis and
    // its share of the major one, so the footprint is covered and never under-filtered.
    static_assert(MipTexture::kMaxAnisotropy == 4, "the tap thresholds below are for four taps");
    const VI one_i = hn::Set(di, 1);
    const auto more = [&](float ratio2) {
      return hn::IfThenElseZero(hn::RebindMask(di, hn::Gt(major2, hn::Mul(hn::Set(d, ratio2), minor2))), one_i);
    };
    const VI taps = hn::IfThenElse(hn::RebindMask(di, isotropic), one_i,
                                   hn::Add(one_i, hn::Add(hn::Add(more(2.25f), more(6.25f)), more(12.25f))));
    const V inv_taps = hn::Div(one, hn::ConvertTo(d, taps));
    const float last = static_cast<float>(levels - 1);
    V lod = hn::Mul(hn::Set(d, 0.5f),
                    fastLog2(hn::Max(hn::Max(minor2, hn::Mul(major2, hn::Mul(inv_taps, inv_taps))), hn::Set(d, 1e-16f))));
    lod = hn::IfThenElse(unbounded, hn::Set(d, last), hn::IfThenZeroElse(point, lod));
    lod = hn::Min(hn::Max(lod, zero), hn::Set(d, last));
    const VI l0 = hn::ConvertTo(di, lod);
    const V f = hn::Sub(lod, hn::ConvertTo(d, l0));
    // Trilinear: level floor(lod) and the next, blended by lod's fraction (below 1/512 the second
    // level changes no 8-bit value).
    const M two_levels = hn::And(hn::Ge(f, hn::Set(d, 1.0f / 512.0f)), hn::Lt(lod, hn::Set(d, last)));
    const V w0 = hn::IfThenElse(two_levels, hn::Sub(one, f), one), w1 = hn::IfThenElseZero(two_levels, f);
    const VI l1 = hn::Add(l0, hn::IfThenElseZero(hn::RebindMask(di, two_levels), one_i));
    // The taps along the major axis, kept within a period of uv (beyond it they land on the
    // coarsest levels anyway); none where the footprint is isotropic.
    V mu = hn::IfThenZeroElse(isotropic, hn::IfThenElse(x_major, xu, yu));
    V mv = hn::IfThenZeroElse(isotropic, hn::IfThenElse(x_major, xv, yv));
    const V n2 = hn::Add(hn::Mul(mu, mu), hn::Mul(mv, mv));
    const V inv_n = hn::IfThenElse(hn::Gt(n2, one), hn::Div(one, hn::Sqrt(n2)), one);
    mu = hn::Mul(mu, inv_n);
    mv = hn::Mul(mv, inv_n);
    const int max_taps = static_cast<int>(hn::GetLane(hn::MaxOfLanes(di, taps)));
    const bool any_second = !hn::AllFalse(d, two_levels);
    int& count = footprint->count[g];
    count = 0;
    for (int j = 0; j < max_taps; ++j) {
      // Tap j at (j + 0.5) / taps - 0.5 of the major axis: spread evenly over its length.
      const V s = hn::Sub(hn::Mul(hn::Set(d, j + 0.5f), inv_taps), hn::Set(d, 0.5f));
      const V tu = hn::Add(u, hn::Mul(s, mu)), tv = hn::Add(v, hn::Mul(s, mv));
      const V w = hn::IfThenElseZero(hn::RebindMask(d, hn::Gt(taps, hn::Set(di, j))), inv_taps);
      address(tex, l0, tu, tv, hn::Mul(w, w0), wrap_s, wrap_t, l, &footprint->lookups[count++]);
      if (any_second) address(tex, l1, tu, tv, hn::Mul(w, w1), wrap_s, wrap_t, l, &footprint->lookups[count++]);
    }
  }
}

// After all the addresses (their texels prefetched) the sums, lane by lane: the loads of one
// lookup do not wait for the arithmetic of the previous one. A lookup's texels (x, y) and
// (x + 1, y) are interpolated along x in 32-bit integers (t0 (1 - ax) + t1 ax with 15-bit weights,
// exact), the same for row y + 1, then the rows blended along y in float with the lane's weight
// folded in; the four channels (R, G, B, unused) of a texel in the lanes of one vector.
void Resolve16(const MipTexture& tex, const MipTexture::Footprint16& footprint, float out[3][16]) {
  const auto* texels = T::texels(tex);
  const float scale = 1.0f / T::kTexelOne;
  for (int lane = 0; lane < footprint.lanes; ++lane) {
    const int count = footprint.count[lane / footprint.group];
#if HWY_TARGET == HWY_SCALAR
    float sum[3] = {0.0f, 0.0f, 0.0f};
    for (int k = 0; k < count; ++k) {
      const MipTexture::Lookup16& q = footprint.lookups[k];
      const int32_t w0 = q.x_weight[0][lane], w1 = q.x_weight[1][lane];
      for (int c = 0; c < 3; ++c) {
        const int32_t t = texels[q.index[0][lane]][c] * w0 + texels[q.index[1][lane]][c] * w1;
        const int32_t b = texels[q.index[2][lane]][c] * w0 + texels[q.index[3][lane]][c] * w1;
        sum[c] = sum[c] + (static_cast<float>(t) * q.top[lane] + static_cast<float>(b) * q.bottom[lane]);
      }
    }
    for (int c = 0; c < 3; ++c) out[c][lane] = sum[c] * scale;
#else
    const hn::FixedTag<float, 4> d4;
    const hn::FixedTag<int32_t, 4> di4;
    const hn::FixedTag<uint16_t, 4> du4;
    auto sum = hn::Zero(d4);
    for (int k = 0; k < count; ++k) {
      const MipTexture::Lookup16& q = footprint.lookups[k];
      const auto w0 = hn::Set(di4, q.x_weight[0][lane]), w1 = hn::Set(di4, q.x_weight[1][lane]);
      const auto texel = [&](int corner) {
        return hn::PromoteTo(di4, hn::LoadU(du4, texels[q.index[corner][lane]].data()));
      };
      const auto t = hn::Add(hn::Mul(texel(0), w0), hn::Mul(texel(1), w1));
      const auto b = hn::Add(hn::Mul(texel(2), w0), hn::Mul(texel(3), w1));
      sum = hn::Add(sum, hn::Add(hn::Mul(hn::ConvertTo(d4, t), hn::Set(d4, q.top[lane])),
                                 hn::Mul(hn::ConvertTo(d4, b), hn::Set(d4, q.bottom[lane]))));
    }
    HWY_ALIGN float rgba[4];
    hn::Store(hn::Mul(sum, hn::Set(d4, scale)), d4, rgba);
    for (int c = 0; c < 3; ++c) out[c][lane] = rgba[c];
#endif
  }
}

// One bilinear lookup on a given level, weight 1, through the same two steps.
void Bilinear(const MipTexture& tex, int level, float u, float v, WrapMode wrap_s, WrapMode wrap_t, float rgb[3]) {
  const D d;
  const DI di;
  MipTexture::Footprint16 f;
  f.lanes = 1;
  f.group = static_cast<int>(hn::Lanes(d));
  f.count[0] = 1;
  address(tex, hn::Set(di, level), reduceCoordinate(hn::Set(d, u), wrap_s), reduceCoordinate(hn::Set(d, v), wrap_t),
          hn::Set(d, 1.0f), wrap_s, wrap_t, 0, &f.lookups[0]);
  float out[3][16];
  Resolve16(tex, f, out);
  for (int c = 0; c < 3; ++c) rgb[c] = out[c][0];
}

}  // namespace vilivo::sim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vilivo::sim {

HWY_EXPORT(Bilinear);
HWY_EXPORT(Footprint16);
HWY_EXPORT(Resolve16);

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

Eigen::Vector3f MipTexture::bilinear(int level, const Eigen::Vector2f& uv, WrapMode wrap_s,
                                     WrapMode wrap_t) const {
  VILIVO_CHECK(level >= 0 && level < levels());
  float rgb[3];
  HWY_DYNAMIC_DISPATCH(Bilinear)(*this, level, uv.x(), uv.y(), wrap_s, wrap_t, rgb);
  return {rgb[0], rgb[1], rgb[2]};
}

Eigen::Vector3f MipTexture::sample(const Eigen::Vector2f& uv, const Eigen::Vector2f& duv_dx,
                                   const Eigen::Vector2f& duv_dy, WrapMode wrap_s,
                                   WrapMode wrap_t) const {
  const float lane[6] = {uv.x(), uv.y(), duv_dx.x(), duv_dx.y(), duv_dy.x(), duv_dy.y()};
  const float* const in[6] = {&lane[0], &lane[1], &lane[2], &lane[3], &lane[4], &lane[5]};  // one lane each
  Footprint16 f;
  footprint16(1, in, wrap_s, wrap_t, &f);
  alignas(64) float out[3][16];
  resolve16(f, out);
  return {out[0][0], out[1][0], out[2][0]};
}

void MipTexture::footprint16(int n, const float* const in[6], WrapMode wrap_s, WrapMode wrap_t,
                             Footprint16* out) const {
  VILIVO_CHECK(n >= 1 && n <= 16);
  HWY_DYNAMIC_DISPATCH(Footprint16)(*this, n, in, wrap_s, wrap_t, out);
}

void MipTexture::resolve16(const Footprint16& footprint, float out[3][16]) const {
  HWY_DYNAMIC_DISPATCH(Resolve16)(*this, footprint, out);
}

}  // namespace vilivo::sim
#endif  // HWY_ONCE
