// bgrToGrey once for every SIMD target (Highway's foreach_target): a vector of pixels a step,
// their three channels de-interleaved and widened to 32 bits, the Q15 sum exact in every lane.
#include "vilivo/frontend/exact_grey.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vilivo/frontend/exact_grey.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <cstdint>

#include "vilivo/core/error.h"

#ifndef VILIVO_FRONTEND_EXACT_GREY_ONCE
#define VILIVO_FRONTEND_EXACT_GREY_ONCE
namespace vilivo::grey {

constexpr int kShift = 15;
constexpr uint32_t kB = 3735, kG = 19235, kR = 9798;
static_assert(kB + kG + kR == 1 << kShift);

inline uint8_t pixel(const uint8_t* bgr) {
  return static_cast<uint8_t>((kB * bgr[0] + kG * bgr[1] + kR * bgr[2] + (1 << (kShift - 1))) >> kShift);
}

}  // namespace vilivo::grey
#endif

HWY_BEFORE_NAMESPACE();
namespace vilivo::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void GreyRow(const uint8_t* bgr, int n, uint8_t* out) {
  const hn::ScalableTag<int32_t> d32;
  const hn::Rebind<uint8_t, decltype(d32)> d8;
  const int lanes = static_cast<int>(hn::Lanes(d32));
  const auto kb = hn::Set(d32, int32_t{grey::kB}), kg = hn::Set(d32, int32_t{grey::kG}), kr = hn::Set(d32, int32_t{grey::kR});
  const auto half = hn::Set(d32, 1 << (grey::kShift - 1));
  int i = 0;
  for (; i + lanes <= n; i += lanes) {
    hn::Vec<decltype(d8)> b, g, r;
    hn::LoadInterleaved3(d8, bgr + 3 * i, b, g, r);
    const auto sum = hn::Add(hn::Add(hn::Mul(hn::PromoteTo(d32, b), kb), hn::Mul(hn::PromoteTo(d32, g), kg)),
                             hn::Add(hn::Mul(hn::PromoteTo(d32, r), kr), half));
    hn::StoreU(hn::DemoteTo(d8, hn::ShiftRight<grey::kShift>(sum)), d8, out + i);
  }
  for (; i < n; ++i) out[i] = grey::pixel(bgr + 3 * i);
}

}  // namespace vilivo::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vilivo {

HWY_EXPORT(GreyRow);

void bgrToGrey(const cv::Mat& bgr, cv::Mat* grey) {
  VILIVO_CHECK_MSG(bgr.type() == CV_8UC3, "bgrToGrey: a CV_8UC3 image");
  VILIVO_CHECK(grey && grey->data != bgr.data);
  grey->create(bgr.size(), CV_8UC1);
  for (int v = 0; v < bgr.rows; ++v) HWY_DYNAMIC_DISPATCH(GreyRow)(bgr.ptr<uint8_t>(v), bgr.cols, grey->ptr<uint8_t>(v));
}

}  // namespace vilivo
#endif  // HWY_ONCE
