#include "vilivo/frontend/exact_resize.h"

// Its two passes once for every SIMD target (Highway's foreach_target), in integer arithmetic
// that is exact on each.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vilivo/frontend/exact_resize.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>
#include <opencv2/core/softfloat.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "vilivo/core/error.h"

HWY_BEFORE_NAMESPACE();
namespace vilivo::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// A source row in 8.8 fixed point at the destination columns: w0 p0 + w1 p1 <= 256 * 255 fits
// 16 bits, so the sums are 16-bit products and adds. The columns before x.first take source sample
// 0, from x.last on the last one. Eight columns at a time with vectors: where their source pairs
// lie within 16 bytes (base[g] >= 0) one load and two byte shuffles (`shuffle`: per group the
// masks to p0 and to p1 lanes); elsewhere the pairs read one by one.
void HorizontalPass(const uint8_t* src, int src_n, const LinearExactResizer::Axis& x, const int* base,
                    const uint8_t* shuffle, int dst_n, uint16_t* out) {
  for (int i = 0; i < x.first; ++i) out[i] = static_cast<uint16_t>(src[0] << 8);
  for (int i = x.last; i < dst_n; ++i) out[i] = static_cast<uint16_t>(src[src_n - 1] << 8);
  int i = x.first;
#if HWY_TARGET != HWY_SCALAR
  const hn::FixedTag<uint8_t, 16> d8;
  const hn::FixedTag<uint16_t, 8> d16;
  for (int g = 0; i + 8 <= x.last; i += 8, ++g) {
    hn::Vec<decltype(d16)> p0, p1;
    if (base[g] >= 0) {
      const auto s = hn::LoadU(d8, src + base[g]);
      p0 = hn::BitCast(d16, hn::TableLookupBytesOr0(s, hn::LoadU(d8, shuffle + 32 * g)));
      p1 = hn::BitCast(d16, hn::TableLookupBytesOr0(s, hn::LoadU(d8, shuffle + 32 * g + 16)));
    } else {
      HWY_ALIGN uint16_t a[8], b[8];
      for (int k = 0; k < 8; ++k) {
        a[k] = src[x.offset[i + k]];
        b[k] = src[x.offset[i + k] + 1];
      }
      p0 = hn::Load(d16, a);
      p1 = hn::Load(d16, b);
    }
    hn::StoreU(hn::Add(hn::Mul(p0, hn::LoadU(d16, x.w0.data() + i)), hn::Mul(p1, hn::LoadU(d16, x.w1.data() + i))),
               d16, out + i);
  }
#else
  (void)base;
  (void)shuffle;
#endif
  for (; i < x.last; ++i) {
    const uint8_t* p = src + x.offset[i];
    out[i] = static_cast<uint16_t>(x.w0[i] * p[0] + x.w1[i] * p[1]);
  }
}

// (a * wa + b * wb + 2^15) >> 16 per column, the weights summing to 256: 32-bit lanes.
void VerticalPass(const uint16_t* a, const uint16_t* b, uint16_t wa, uint16_t wb, int n, uint8_t* out) {
  const hn::ScalableTag<int32_t> d32;
  const hn::Rebind<uint16_t, decltype(d32)> d16;
  const hn::Rebind<uint8_t, decltype(d32)> d8;
  const int lanes = static_cast<int>(hn::Lanes(d32));
  const auto va = hn::Set(d32, wa), vb = hn::Set(d32, wb), round = hn::Set(d32, 1 << 15);
  int i = 0;
  for (; i + lanes <= n; i += lanes) {
    const auto sa = hn::Mul(hn::BitCast(d32, hn::PromoteTo(hn::RebindToUnsigned<decltype(d32)>(), hn::LoadU(d16, a + i))), va);
    const auto sb = hn::Mul(hn::BitCast(d32, hn::PromoteTo(hn::RebindToUnsigned<decltype(d32)>(), hn::LoadU(d16, b + i))), vb);
    hn::StoreU(hn::DemoteTo(d8, hn::ShiftRight<16>(hn::Add(hn::Add(sa, sb), round))), d8, out + i);
  }
  for (; i < n; ++i)
    out[i] = static_cast<uint8_t>(
        (static_cast<uint32_t>(a[i]) * wa + static_cast<uint32_t>(b[i]) * wb + (1u << 15)) >> 16);
}

}  // namespace vilivo::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vilivo {

HWY_EXPORT(HorizontalPass);
HWY_EXPORT(VerticalPass);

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

// A row in 8.8 fixed point rounded to 8 bits (the rows above and below the source's span).
void roundRow(const uint16_t* a, int n, uint8_t* out) {
  for (int i = 0; i < n; ++i) out[i] = static_cast<uint8_t>((a[i] + 128) >> 8);
}

}  // namespace

LinearExactResizer::LinearExactResizer(cv::Size src, cv::Size dst)
    : src_(src), dst_(dst) {
  VILIVO_CHECK_MSG(src.width > 0 && src.height > 0 && dst.width > 0 && dst.height > 0,
                   "LinearExactResizer: empty size");
  x_ = axisTaps(src.width, dst.width);
  y_ = axisTaps(src.height, dst.height);
  for (int i = x_.first; i + 8 <= x_.last; i += 8) {
    const int first = x_.offset[i];
    const bool fits = x_.offset[i + 7] + 1 - first < 16 && first + 16 <= src.width;
    x_group_base_.push_back(fits ? first : -1);
    uint8_t masks[2][16];
    for (int k = 0; k < 8; ++k) {
      const int rel = fits ? x_.offset[i + k] - first : 0;
      for (int m = 0; m < 2; ++m) {  // p0 (rel) and p1 (rel + 1) in the low byte of a 16-bit lane
        masks[m][2 * k] = static_cast<uint8_t>(rel + m);
        masks[m][2 * k + 1] = 0x80;
      }
    }
    x_shuffle_.insert(x_shuffle_.end(), masks[0], masks[0] + 16);
    x_shuffle_.insert(x_shuffle_.end(), masks[1], masks[1] + 16);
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
    HWY_DYNAMIC_DISPATCH(HorizontalPass)(src.ptr<uint8_t>(r), src.cols, x, x_group_base_.data(), x_shuffle_.data(),
                                         w, rows[k]);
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
      HWY_DYNAMIC_DISPATCH(VerticalPass)(a, b, y.w0[i], y.w1[i], w, out);
    }
  }
}

}  // namespace vilivo
#endif  // HWY_ONCE
