#include "vilivo/frontend/exact_resize.h"

#include <emmintrin.h>
#include <opencv2/core/softfloat.hpp>
#include <tmmintrin.h>  // SSSE3, used behind a runtime check

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "vilivo/core/error.h"

namespace vilivo {
namespace {

using AxisTaps = LinearExactResizer::Axis;

AxisTaps axisTaps(int src_n, int dst_n) {
  AxisTaps t;
  t.offset.assign(dst_n, 0);
  t.w0.assign(dst_n, 0);
  t.w1.assign(dst_n, 0);
  t.first = 0;
  t.last = dst_n;
  const cv::softdouble inv_scale(static_cast<double>(dst_n) / src_n);
  const cv::softdouble scale = cv::softdouble::one() / inv_scale;
  const cv::softdouble half(0.5);
  for (int i = 0; i < dst_n; ++i) {
    const cv::softdouble pos = scale * (cv::softdouble(i) + half) - half;
    const int floor_pos = cvFloor(pos);
    if (floor_pos >= 0 && src_n > 1) {
      if (floor_pos < src_n - 1) {
        t.offset[i] = floor_pos;
        const cv::softdouble frac = pos - cv::softdouble(floor_pos);
        const int w1 = frac.getSign() ? 0 : cvRound(frac * cv::softdouble(256));
        t.w1[i] = static_cast<uint16_t>(w1);
        t.w0[i] = static_cast<uint16_t>(256 - w1);
      } else {
        t.offset[i] = src_n - 1;
        t.last = std::min(t.last, i);
      }
    } else {
      t.first = std::max(t.first, i + 1);
    }
  }
  t.first = std::min(t.first, dst_n);
  t.last = std::max(t.last, t.first);
  return t;
}

inline int pairAt(const uint8_t* p) {
  uint16_t v;
  std::memcpy(&v, p, 2);
  return v;
}

// The weighted sums of eight columns (<= 65280 each, in two int32 vectors) stored as uint16:
// packed through the signed range.
__attribute__((always_inline)) inline void storeEight(__m128i lo, __m128i hi, uint16_t* out) {
  const __m128i bias32 = _mm_set1_epi32(32768);
  const __m128i packed = _mm_packs_epi32(_mm_sub_epi32(lo, bias32), _mm_sub_epi32(hi, bias32));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out),
                   _mm_xor_si128(packed, _mm_set1_epi16(static_cast<int16_t>(0x8000))));
}

// Eight columns: their source pairs gathered as 16-bit words, widened to (p0, p1) lanes and
// weighted with pmaddwd (`pairs`: w0, w1 interleaved).
__attribute__((always_inline)) inline void gatherEight(const uint8_t* src, const int* o,
                                                       const int16_t* pairs, uint16_t* out) {
  __m128i p = _mm_cvtsi32_si128(pairAt(src + o[0]));
  p = _mm_insert_epi16(p, pairAt(src + o[1]), 1);
  p = _mm_insert_epi16(p, pairAt(src + o[2]), 2);
  p = _mm_insert_epi16(p, pairAt(src + o[3]), 3);
  p = _mm_insert_epi16(p, pairAt(src + o[4]), 4);
  p = _mm_insert_epi16(p, pairAt(src + o[5]), 5);
  p = _mm_insert_epi16(p, pairAt(src + o[6]), 6);
  p = _mm_insert_epi16(p, pairAt(src + o[7]), 7);
  const __m128i zero = _mm_setzero_si128();
  storeEight(_mm_madd_epi16(_mm_unpacklo_epi8(p, zero), _mm_loadu_si128(reinterpret_cast<const __m128i*>(pairs))),
             _mm_madd_epi16(_mm_unpackhi_epi8(p, zero), _mm_loadu_si128(reinterpret_cast<const __m128i*>(pairs + 8))),
             out);
}

// The columns before x.first (source sample 0) and from x.last on (the last source sample).
__attribute__((always_inline)) inline void clampedColumns(const uint8_t* src, int src_n, const AxisTaps& x,
                                                          int dst_n, uint16_t* out) {
  for (int i = 0; i < x.first; ++i) out[i] = static_cast<uint16_t>(src[0] << 8);
  for (int i = x.last; i < dst_n; ++i) out[i] = static_cast<uint16_t>(src[src_n - 1] << 8);
}
// The columns from `i` to x.last, one by one.
__attribute__((always_inline)) inline void remainingColumns(const uint8_t* src, const AxisTaps& x, int i,
                                                            uint16_t* out) {
  for (; i < x.last; ++i) {
    const uint8_t* p = src + x.offset[i];
    out[i] = static_cast<uint16_t>(x.w0[i] * p[0] + x.w1[i] * p[1]);
  }
}

// A source row in 8.8 fixed point at the destination columns.
void horizontalPass(const uint8_t* src, int src_n, const AxisTaps& x, const int16_t* pairs,
                    int dst_n, uint16_t* out) {
  clampedColumns(src, src_n, x, dst_n, out);
  int i = x.first;
  for (; i + 8 <= x.last; i += 8) gatherEight(src, x.offset.data() + i, pairs + 2 * i, out + i);
  remainingColumns(src, x, i, out);
}

// The same with SSSE3 where the CPU has it: eight columns whose source pairs lie within 16 bytes
// are one load and two byte shuffles into (p0, p1) lanes (`shuffle`: 32 bytes per group, `base`:
// the group's first source byte, -1 where the pairs spread wider or the load would pass the row).
__attribute__((target("ssse3"))) void horizontalPassSsse3(const uint8_t* src, int src_n,
                                                          const AxisTaps& x, const int16_t* pairs,
                                                          const int* base, const uint8_t* shuffle,
                                                          int dst_n, uint16_t* out) {
  clampedColumns(src, src_n, x, dst_n, out);
  int i = x.first;
  for (int g = 0; i + 8 <= x.last; i += 8, ++g) {
    if (base[g] < 0) {
      gatherEight(src, x.offset.data() + i, pairs + 2 * i, out + i);
      continue;
    }
    const __m128i s = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + base[g]));
    const __m128i* m = reinterpret_cast<const __m128i*>(shuffle + 32 * g);
    storeEight(_mm_madd_epi16(_mm_shuffle_epi8(s, _mm_loadu_si128(m)),
                              _mm_loadu_si128(reinterpret_cast<const __m128i*>(pairs + 2 * i))),
               _mm_madd_epi16(_mm_shuffle_epi8(s, _mm_loadu_si128(m + 1)),
                              _mm_loadu_si128(reinterpret_cast<const __m128i*>(pairs + 2 * i + 8))),
               out + i);
  }
  remainingColumns(src, x, i, out);
}

// (a * wa + b * wb + 2^15) >> 16 per column, the weights summing to 256.
void verticalPass(const uint16_t* a, const uint16_t* b, uint16_t wa, uint16_t wb, int n,
                  uint8_t* out) {
  int i = 0;
  const __m128i va = _mm_set1_epi16(static_cast<int16_t>(wa));
  const __m128i vb = _mm_set1_epi16(static_cast<int16_t>(wb));
  const __m128i round = _mm_set1_epi32(1 << 15);
  auto eight = [&](int k) {
    const __m128i ra = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + k));
    const __m128i rb = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + k));
    const __m128i alo = _mm_mullo_epi16(ra, va), ahi = _mm_mulhi_epu16(ra, va);
    const __m128i blo = _mm_mullo_epi16(rb, vb), bhi = _mm_mulhi_epu16(rb, vb);
    const __m128i s0 = _mm_add_epi32(_mm_add_epi32(_mm_unpacklo_epi16(alo, ahi),
                                                   _mm_unpacklo_epi16(blo, bhi)), round);
    const __m128i s1 = _mm_add_epi32(_mm_add_epi32(_mm_unpackhi_epi16(alo, ahi),
                                                   _mm_unpackhi_epi16(blo, bhi)), round);
    return _mm_packs_epi32(_mm_srli_epi32(s0, 16), _mm_srli_epi32(s1, 16));
  };
  for (; i + 16 <= n; i += 16)
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), _mm_packus_epi16(eight(i), eight(i + 8)));
  for (; i < n; ++i)
    out[i] = static_cast<uint8_t>(
        (static_cast<uint32_t>(a[i]) * wa + static_cast<uint32_t>(b[i]) * wb + (1u << 15)) >> 16);
}

// A row in 8.8 fixed point rounded to 8 bits (the rows above and below the source's span).
void roundRow(const uint16_t* a, int n, uint8_t* out) {
  for (int i = 0; i < n; ++i) out[i] = static_cast<uint8_t>((a[i] + 128) >> 8);
}

}  // namespace

LinearExactResizer::LinearExactResizer(cv::Size src, cv::Size dst, bool allow_ssse3)
    : src_(src), dst_(dst) {
  VILIVO_CHECK_MSG(src.width > 0 && src.height > 0 && dst.width > 0 && dst.height > 0,
                   "LinearExactResizer: empty size");
  x_ = axisTaps(src.width, dst.width);
  y_ = axisTaps(src.height, dst.height);
  x_pairs_.resize(2 * static_cast<size_t>(dst.width));
  for (int i = 0; i < dst.width; ++i) {
    x_pairs_[2 * i] = static_cast<int16_t>(x_.w0[i]);
    x_pairs_[2 * i + 1] = static_cast<int16_t>(x_.w1[i]);
  }
  ssse3_ = allow_ssse3 && __builtin_cpu_supports("ssse3");
  for (int i = x_.first; i + 8 <= x_.last; i += 8) {
    const int first = x_.offset[i];
    const bool fits = x_.offset[i + 7] + 1 - first < 16 && first + 16 <= src.width;
    x_group_base_.push_back(fits ? first : -1);
    for (int k = 0; k < 8; ++k) {
      const int rel = fits ? x_.offset[i + k] - first : 0;
      const uint8_t lane[4] = {static_cast<uint8_t>(rel), 0x80, static_cast<uint8_t>(rel + 1), 0x80};
      x_shuffle_.insert(x_shuffle_.end(), lane, lane + 4);
    }
  }
}

void LinearExactResizer::resize(const cv::Mat& src, cv::Mat& dst) const {
  VILIVO_CHECK_MSG(src.type() == CV_8UC1 && dst.type() == CV_8UC1 && src.size() == src_ &&
                       dst.size() == dst_,
                   "LinearExactResizer::resize: CV_8UC1 images of the constructor's sizes");
  VILIVO_CHECK_MSG(src.data != dst.data, "LinearExactResizer::resize does not work in place");
  if (src.size() == dst.size()) {  // cv::resize copies
    src.copyTo(dst);
    return;
  }
  const AxisTaps& x = x_;
  const AxisTaps& y = y_;
  const int w = dst.cols;
  std::vector<uint16_t> buffer(2 * static_cast<size_t>(w));
  uint16_t* rows[2] = {buffer.data(), buffer.data() + w};
  int held[2] = {-1, -1};  // the source row each buffer holds
  auto row = [&](int r) -> const uint16_t* {
    for (int k = 0; k < 2; ++k)
      if (held[k] == r) return rows[k];
    // Replace the buffer that does not hold r - 1 (rows are asked in increasing pairs).
    const int k = held[0] == r - 1 ? 1 : 0;
    if (ssse3_)
      horizontalPassSsse3(src.ptr<uint8_t>(r), src.cols, x, x_pairs_.data(), x_group_base_.data(),
                          x_shuffle_.data(), w, rows[k]);
    else
      horizontalPass(src.ptr<uint8_t>(r), src.cols, x, x_pairs_.data(), w, rows[k]);
    held[k] = r;
    return rows[k];
  };
  for (int i = 0; i < dst.rows; ++i) {
    uint8_t* out = dst.ptr<uint8_t>(i);
    if (i < y.first) {
      roundRow(row(0), w, out);
    } else if (i >= y.last) {
      roundRow(row(src.rows - 1), w, out);
    } else {
      const int r = y.offset[i];
      const uint16_t* a = row(r);
      const uint16_t* b = row(r + 1);
      verticalPass(a, b, y.w0[i], y.w1[i], w, out);
    }
  }
}

}  // namespace vilivo
