// MipTexture's footprint16 and resolve16 sixteen lanes at a time, for CPUs with AVX-512 (F, BW,
// DQ, VL). Lane for lane these are the operations of texture.cc's SSE2 code, in the same order,
// so the bytes are the same: IEEE additions, multiplications, divisions and square roots round
// alike at any width, comparisons are the same predicates, masks stand in for SSE's and/andnot
// selects. The file is compiled with -ffp-contract=off (sim/CMakeLists.txt): the AVX-512 target
// would let GCC fuse a product and a sum into an FMA, which rounds once where SSE2 rounds twice.
// Lanes the SSE2 code would not look up again (fewer taps, one level) add weight-0 lookups here,
// which add +0 to a lane's sum and change nothing.
//
// Compiled on its own (not in a unity file): VILIVO_AVX512_BEGIN must not reach other files.
#include <immintrin.h>

#include <algorithm>
#include <cstddef>
#include <limits>

#include "vilivo/core/avx512.h"
#include "sim/render/texture.h"

VILIVO_AVX512_BEGIN

namespace vilivo::sim {

namespace {

inline __m512 set1(float x) { return _mm512_set1_ps(x); }

// floor(x) as float and as int, for |x| < 2^31 (floorPs in texture.cc).
inline void floor16(__m512 x, __m512* f, __m512i* i) {
  const __m512i t = _mm512_cvttps_epi32(x);
  const __m512 tf = _mm512_cvtepi32_ps(t);
  const __mmask16 up = _mm512_cmp_ps_mask(tf, x, _CMP_GT_OS);  // truncated towards zero from below
  *i = _mm512_mask_sub_epi32(t, up, t, _mm512_set1_epi32(1));
  *f = _mm512_mask_sub_ps(tf, up, tf, set1(1.0f));
}

// reduceCoordinate4 in texture.cc.
inline __m512 reduceCoordinate16(__m512 u, WrapMode mode) {
  if (mode == WrapMode::kClampToEdge)  // max() takes its second operand for NaN: -1
    return _mm512_min_ps(_mm512_max_ps(u, set1(-1.0f)), set1(2.0f));
  const __m512 abs_u = _mm512_castsi512_ps(
      _mm512_andnot_si512(_mm512_castps_si512(set1(-0.0f)), _mm512_castps_si512(u)));
  const __mmask16 ok = _mm512_cmp_ps_mask(abs_u, set1(8388608.0f), _CMP_LT_OS);  // false for NaN
  __m512 f;
  __m512i i;
  if (mode == WrapMode::kMirroredRepeat) {
    floor16(_mm512_mul_ps(set1(0.5f), _mm512_maskz_mov_ps(ok, u)), &f, &i);
    return _mm512_maskz_mov_ps(ok, _mm512_sub_ps(u, _mm512_mul_ps(set1(2.0f), f)));
  }
  floor16(_mm512_maskz_mov_ps(ok, u), &f, &i);
  return _mm512_maskz_mov_ps(ok, _mm512_sub_ps(u, f));
}

// fastLog2 in texture.cc.
inline __m512 fastLog2(__m512 x) {
  const __m512i bits = _mm512_castps_si512(x);
  const __m512 e = _mm512_cvtepi32_ps(_mm512_sub_epi32(_mm512_srli_epi32(bits, 23), _mm512_set1_epi32(127)));
  const __m512 m = _mm512_castsi512_ps(_mm512_or_si512(_mm512_and_si512(bits, _mm512_set1_epi32(0x007fffff)),
                                                       _mm512_set1_epi32(0x3f800000)));
  const __m512 t = _mm512_sub_ps(m, set1(1.0f));
  __m512 p = _mm512_add_ps(set1(-0.5772507f), _mm512_mul_ps(t, set1(0.1563862f)));
  p = _mm512_add_ps(set1(1.4208645f), _mm512_mul_ps(t, p));
  return _mm512_add_ps(e, _mm512_mul_ps(t, p));
}

// wrapPair in texture.cc: the texels that lattice indices i and i + 1 stand for.
inline void wrapPair16(__m512i i, __m512i n, WrapMode mode, __m512i* a, __m512i* b) {
  const __m512i one = _mm512_set1_epi32(1);
  const __m512i i1 = _mm512_add_epi32(i, one);
  const __m512i mask = _mm512_sub_epi32(n, one);
  if (mode == WrapMode::kRepeat && _mm512_test_epi32_mask(n, mask) == 0) {  // powers of two
    *a = _mm512_and_si512(i, mask);
    *b = _mm512_and_si512(i1, mask);
    return;
  }
  alignas(64) int ia[16], ib[16], size[16];
  _mm512_store_si512(ia, i);
  _mm512_store_si512(size, n);
  for (int k = 0; k < 16; ++k) {
    ib[k] = wrapTexelIndex(ia[k] + 1, size[k], mode);
    ia[k] = wrapTexelIndex(ia[k], size[k], mode);
  }
  *a = _mm512_load_si512(ia);
  *b = _mm512_load_si512(ib);
}

}  // namespace

// The AVX-512 code's helper with access to the texture's levels and texels.
struct MipTexture::Avx512 {
  static void address16(const MipTexture& texture, __m512i level, __m512 u, __m512 v, __m512 weight,
                        WrapMode wrap_s, WrapMode wrap_t, Lookup16* out);
};

// address4 in texture.cc, for all sixteen lanes.
void MipTexture::Avx512::address16(const MipTexture& texture, __m512i level, __m512 u, __m512 v,
                                   __m512 weight, WrapMode wrap_s, WrapMode wrap_t, Lookup16* out) {
  const std::vector<Level>& levels_ = texture.levels_;
  const auto& texels_ = texture.texels_;
  const __m512 one = set1(1.0f);
  const __m512 scale = _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_sub_epi32(_mm512_set1_epi32(127), level), 23));
  const auto size = [&](int level0) {
    const __m512i t = _mm512_cvttps_epi32(_mm512_mul_ps(set1(static_cast<float>(level0)), scale));
    return _mm512_max_ps(_mm512_cvtepi32_ps(t), one);
  };
  const __m512 W = size(levels_[0].width), H = size(levels_[0].height);
  const __m512i w = _mm512_cvttps_epi32(W), h = _mm512_cvttps_epi32(H);
  const __m512 half = set1(0.5f);
  const __m512 x = _mm512_sub_ps(_mm512_mul_ps(u, W), half), y = _mm512_sub_ps(_mm512_mul_ps(v, H), half);
  __m512 fx, fy;
  __m512i ix, iy;
  floor16(x, &fx, &ix);
  floor16(y, &fy, &iy);
  const __m512 ax = _mm512_sub_ps(x, fx), ay = _mm512_sub_ps(y, fy);
  __m512i xa, xb, ya, yb;
  wrapPair16(ix, w, wrap_s, &xa, &xb);
  wrapPair16(iy, h, wrap_t, &ya, &yb);
  // Level::index(), the levels' offsets gathered (a Level is four ints, the offset the last).
  static_assert(sizeof(Level) == 4 * sizeof(int) && offsetof(Level, offset) == 3 * sizeof(int));
  const __m512i offset = _mm512_i32gather_epi32(_mm512_slli_epi32(level, 2), &levels_[0].offset, 4);
  const __m512i three = _mm512_set1_epi32(3);
  const __m512i stride = _mm512_slli_epi32(_mm512_srai_epi32(_mm512_add_epi32(w, three), 2), 4);
  const auto column = [&](__m512i c) {
    return _mm512_add_epi32(_mm512_slli_epi32(_mm512_srai_epi32(c, 2), 4), _mm512_and_si512(c, three));
  };
  const auto row = [&](__m512i r) {
    return _mm512_add_epi32(_mm512_add_epi32(offset, _mm512_mullo_epi32(_mm512_srai_epi32(r, 2), stride)),
                            _mm512_slli_epi32(_mm512_and_si512(r, three), 2));
  };
  const __m512i ca = column(xa), cb = column(xb), ra = row(ya), rb = row(yb);
  _mm512_store_si512(out->index[0], _mm512_add_epi32(ra, ca));
  _mm512_store_si512(out->index[1], _mm512_add_epi32(ra, cb));
  _mm512_store_si512(out->index[2], _mm512_add_epi32(rb, ca));
  _mm512_store_si512(out->index[3], _mm512_add_epi32(rb, cb));
  const __m512i wx1 = _mm512_cvtps_epi32(_mm512_mul_ps(ax, set1(kTexelOne)));
  const __m512i wx0 = _mm512_sub_epi32(_mm512_set1_epi32(kTexelOne), wx1);
  _mm512_store_si512(out->x_weights, _mm512_or_si512(wx0, _mm512_slli_epi32(wx1, 16)));
  const __m512 scaled = _mm512_mul_ps(weight, set1(1.0f / kTexelOne));
  _mm512_store_ps(out->top, _mm512_mul_ps(scaled, _mm512_sub_ps(one, ay)));
  _mm512_store_ps(out->bottom, _mm512_mul_ps(scaled, ay));
  const char* texels = reinterpret_cast<const char*>(texels_.data());
  for (int k = 0; k < 16; ++k) {
    _mm_prefetch(texels + sizeof(texels_[0]) * static_cast<unsigned>(out->index[0][k]), _MM_HINT_T0);
    _mm_prefetch(texels + sizeof(texels_[0]) * static_cast<unsigned>(out->index[3][k]), _MM_HINT_T0);
  }
}

// footprintGroup in texture.cc, for all sixteen lanes; lanes n .. 15 repeat lane n - 1.
void MipTexture::footprint16Avx512(int n, const float* const in[6], WrapMode wrap_s, WrapMode wrap_t,
                                   Footprint16* footprint) const {
  const __m512 zero = _mm512_setzero_ps(), one = set1(1.0f);
  const __mmask16 live = static_cast<__mmask16>((1u << n) - 1);
  const __m512i repeat = _mm512_min_epi32(
      _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15), _mm512_set1_epi32(n - 1));
  const auto load = [&](int c) { return _mm512_permutexvar_ps(repeat, _mm512_maskz_loadu_ps(live, in[c])); };
  const __m512 u = reduceCoordinate16(load(0), wrap_s);
  const __m512 v = reduceCoordinate16(load(1), wrap_t);
  const __m512 xu = load(2), xv = load(3), yu = load(4), yv = load(5);
  const __m512 W = set1(static_cast<float>(width())), H = set1(static_cast<float>(height()));
  const __m512 ax_u = _mm512_mul_ps(xu, W), ax_v = _mm512_mul_ps(xv, H);
  const __m512 ay_u = _mm512_mul_ps(yu, W), ay_v = _mm512_mul_ps(yv, H);
  const __m512 lx2 = _mm512_add_ps(_mm512_mul_ps(ax_u, ax_u), _mm512_mul_ps(ax_v, ax_v));
  const __m512 ly2 = _mm512_add_ps(_mm512_mul_ps(ay_u, ay_u), _mm512_mul_ps(ay_v, ay_v));
  const __m512 max_float = set1(std::numeric_limits<float>::max());
  const __mmask16 unbounded = _mm512_cmp_ps_mask(lx2, max_float, _CMP_NLE_US) |
                              _mm512_cmp_ps_mask(ly2, max_float, _CMP_NLE_US);
  const __mmask16 x_major = _mm512_cmp_ps_mask(lx2, ly2, _CMP_GE_OS);
  const __m512 major2 = _mm512_mask_blend_ps(x_major, ly2, lx2), minor2 = _mm512_mask_blend_ps(x_major, lx2, ly2);
  const __mmask16 point = static_cast<__mmask16>(~unbounded & _mm512_cmp_ps_mask(major2, set1(1e-24f), _CMP_LE_OS));
  const __mmask16 isotropic = unbounded | point;
  static_assert(kMaxAnisotropy == 4, "the tap thresholds below are for four taps");
  const __m512i one_i = _mm512_set1_epi32(1);
  __m512i taps = one_i;
  for (const float ratio : {2.25f, 6.25f, 12.25f})
    taps = _mm512_mask_add_epi32(taps, _mm512_cmp_ps_mask(major2, _mm512_mul_ps(set1(ratio), minor2), _CMP_GT_OS),
                                 taps, one_i);
  taps = _mm512_mask_mov_epi32(taps, isotropic, one_i);
  const __m512 inv_taps = _mm512_div_ps(one, _mm512_cvtepi32_ps(taps));
  const float last = static_cast<float>(levels() - 1);
  __m512 lod = _mm512_mul_ps(
      set1(0.5f), fastLog2(_mm512_max_ps(_mm512_max_ps(minor2, _mm512_mul_ps(major2, _mm512_mul_ps(inv_taps, inv_taps))),
                                         set1(1e-16f))));
  lod = _mm512_mask_blend_ps(unbounded, _mm512_mask_blend_ps(point, lod, zero), set1(last));
  lod = _mm512_min_ps(_mm512_max_ps(lod, zero), set1(last));
  const __m512i l0 = _mm512_cvttps_epi32(lod);
  const __m512 f = _mm512_sub_ps(lod, _mm512_cvtepi32_ps(l0));
  const __mmask16 two_levels = _mm512_cmp_ps_mask(f, set1(1.0f / 512.0f), _CMP_GE_OS) &
                               _mm512_cmp_ps_mask(lod, set1(static_cast<float>(levels() - 1)), _CMP_LT_OS);
  const __m512 w0 = _mm512_mask_blend_ps(two_levels, one, _mm512_sub_ps(one, f));
  const __m512 w1 = _mm512_maskz_mov_ps(two_levels, f);
  const __m512i l1 = _mm512_mask_add_epi32(l0, two_levels, l0, one_i);
  const __mmask16 anisotropic = static_cast<__mmask16>(~isotropic);
  __m512 mu = _mm512_maskz_mov_ps(anisotropic, _mm512_mask_blend_ps(x_major, yu, xu));
  __m512 mv = _mm512_maskz_mov_ps(anisotropic, _mm512_mask_blend_ps(x_major, yv, xv));
  const __m512 n2 = _mm512_add_ps(_mm512_mul_ps(mu, mu), _mm512_mul_ps(mv, mv));
  const __mmask16 long_axis = _mm512_cmp_ps_mask(n2, one, _CMP_GT_OS);
  const __m512 inv_n = _mm512_mask_blend_ps(long_axis, one, _mm512_div_ps(one, _mm512_sqrt_ps(n2)));
  mu = _mm512_mul_ps(mu, inv_n);
  mv = _mm512_mul_ps(mv, inv_n);
  const int max_taps = _mm512_reduce_max_epi32(taps);
  const bool any_second = two_levels != 0;
  int count = 0;
  for (int j = 0; j < max_taps; ++j) {
    const __m512 s = _mm512_sub_ps(_mm512_mul_ps(set1(j + 0.5f), inv_taps), set1(0.5f));
    const __m512 tu = _mm512_add_ps(u, _mm512_mul_ps(s, mu)), tv = _mm512_add_ps(v, _mm512_mul_ps(s, mv));
    const __m512 w = _mm512_maskz_mov_ps(_mm512_cmpgt_epi32_mask(taps, _mm512_set1_epi32(j)), inv_taps);
    Avx512::address16(*this, l0, tu, tv, _mm512_mul_ps(w, w0), wrap_s, wrap_t, &footprint->lookups[count++]);
    if (any_second) Avx512::address16(*this, l1, tu, tv, _mm512_mul_ps(w, w1), wrap_s, wrap_t, &footprint->lookups[count++]);
  }
  footprint->count[0] = count;
}

// resolveGroup in texture.cc, four lanes a register: each 128-bit part holds one lane's R, G, B
// and the unused fourth channel, as the SSE2 code's registers do.
void MipTexture::resolve16Avx512(const Footprint16& footprint, float out[3][16]) const {
  const long long* texels = reinterpret_cast<const long long*>(texels_.data());
  static_assert(sizeof(texels_[0]) == 8, "a texel is four 16-bit words");
  // Texels a and b of a lane, as gathered (a in the low eight bytes), interleaved word by word
  // as SSE2's unpacklo_epi16(a, b): a.R b.R a.G b.G a.B b.B a.A b.A.
  const __m512i interleave = _mm512_broadcast_i32x4(
      _mm_setr_epi8(0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15));
  const __m512i spread = _mm512_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3);
  const int quads = (footprint.lanes + 3) / 4;
  __m512 sum[4] = {_mm512_setzero_ps(), _mm512_setzero_ps(), _mm512_setzero_ps(), _mm512_setzero_ps()};
  for (int j = 0; j < footprint.count[0]; ++j) {
    const Lookup16& q = footprint.lookups[j];
    for (int quad = 0; quad < quads; ++quad) {
      const int l = 4 * quad;
      const auto pairs = [&](const int* a, const int* b) {  // a0 b0 a1 b1 a2 b2 a3 b3
        const __m128i va = _mm_load_si128(reinterpret_cast<const __m128i*>(a + l));
        const __m128i vb = _mm_load_si128(reinterpret_cast<const __m128i*>(b + l));
        return _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_unpacklo_epi32(va, vb)),
                                       _mm_unpackhi_epi32(va, vb), 1);
      };
      const __m512i top = _mm512_shuffle_epi8(_mm512_i32gather_epi64(pairs(q.index[0], q.index[1]), texels, 8), interleave);
      const __m512i bottom = _mm512_shuffle_epi8(_mm512_i32gather_epi64(pairs(q.index[2], q.index[3]), texels, 8), interleave);
      const __m512i w = _mm512_permutexvar_epi32(
          spread, _mm512_castsi128_si512(_mm_load_si128(reinterpret_cast<const __m128i*>(q.x_weights + l))));
      const __m512 wt = _mm512_permutexvar_ps(spread, _mm512_castps128_ps512(_mm_load_ps(q.top + l)));
      const __m512 wb = _mm512_permutexvar_ps(spread, _mm512_castps128_ps512(_mm_load_ps(q.bottom + l)));
      const __m512 t = _mm512_cvtepi32_ps(_mm512_madd_epi16(top, w));
      const __m512 b = _mm512_cvtepi32_ps(_mm512_madd_epi16(bottom, w));
      sum[quad] = _mm512_add_ps(sum[quad], _mm512_add_ps(_mm512_mul_ps(t, wt), _mm512_mul_ps(b, wb)));
    }
  }
  // Back to channels by lanes, in linear RGB.
  const __m512 scale = set1(1.0f / kTexelOne);
  for (__m512& s : sum) s = _mm512_mul_ps(s, scale);
  const __m512i first_two = _mm512_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28, 1, 5, 9, 13, 17, 21, 25, 29);
  const __m512i last_two = _mm512_setr_epi32(2, 6, 10, 14, 18, 22, 26, 30, 3, 7, 11, 15, 19, 23, 27, 31);
  const __m512i low = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23);
  const __m512i high = _mm512_setr_epi32(8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31);
  // rg0: R of lanes 0-7, then their G; rg1 the same of lanes 8-15.
  const __m512 rg0 = _mm512_permutex2var_ps(sum[0], first_two, sum[1]);
  const __m512 rg1 = _mm512_permutex2var_ps(sum[2], first_two, sum[3]);
  const __m512 ba0 = _mm512_permutex2var_ps(sum[0], last_two, sum[1]);
  const __m512 ba1 = _mm512_permutex2var_ps(sum[2], last_two, sum[3]);
  _mm512_storeu_ps(out[0], _mm512_permutex2var_ps(rg0, low, rg1));
  _mm512_storeu_ps(out[1], _mm512_permutex2var_ps(rg0, high, rg1));
  _mm512_storeu_ps(out[2], _mm512_permutex2var_ps(ba0, low, ba1));
}

}  // namespace vilivo::sim

VILIVO_AVX512_END
