// SurroundView's table walk, once for every SIMD target (Highway's foreach_target): per bird's-eye
// pixel the bilinear blend of its two taps in 32-bit integer sums, so every target gives the same
// bytes (the sums are exact; the order of the additions does not matter).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vilivo/frontend/surround_view_walk.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include <cstring>

#include "vilivo/frontend/surround_view.h"  // kMaskUnobserved
#include "vilivo/frontend/surround_view_walk.h"

HWY_BEFORE_NAMESPACE();
namespace vilivo::internal::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using W = SurroundWalk;

// One pixel's bilinear blend of its taps into bgr[0..2]. With vectors: the three channels (and a
// fourth byte that is never used) in the lanes of a 32-bit vector, each of a slot's four source
// pixels read as 4 bytes, widened and times its weight. The bottom-right pixel is read as the 4
// bytes that end with its three (a camera's last pixel has nothing after it) and moved down a lane.
HWY_INLINE void blendPixel(const W& w, const uint32_t* code, const uint16_t* weight, int taps, uint8_t* bgr) {
  constexpr uint32_t kOffsetMask = (1u << W::kOffsetBits) - 1;
  constexpr int32_t kHalf = 1 << (W::kQ - 1);
#if HWY_TARGET == HWY_SCALAR
  int32_t acc[3] = {kHalf, kHalf, kHalf};
  for (int k = 0; k < taps; ++k) {
    const uint32_t cam = code[k] >> W::kCameraShift;
    const uint8_t* tl = w.image[cam] + 3 * static_cast<size_t>(code[k] & kOffsetMask);
    const uint8_t* bl = tl + w.stride[cam];
    const uint16_t* q = weight + 4 * k;
    for (int c = 0; c < 3; ++c) acc[c] += q[0] * tl[c] + q[1] * bl[c] + q[2] * tl[3 + c] + q[3] * bl[3 + c];
  }
  for (int c = 0; c < 3; ++c) bgr[c] = static_cast<uint8_t>(acc[c] >> W::kQ);
#else
  const hn::FixedTag<int32_t, 4> d32;
  const hn::FixedTag<uint8_t, 4> d8;
  auto acc = hn::Set(d32, kHalf), acc_br = hn::Zero(d32);
  for (int k = 0; k < taps; ++k) {
    const uint32_t cam = code[k] >> W::kCameraShift;
    const uint8_t* tl = w.image[cam] + 3 * static_cast<size_t>(code[k] & kOffsetMask);
    const uint8_t* bl = tl + w.stride[cam];
    const uint16_t* q = weight + 4 * k;
    const auto pixel = [&](const uint8_t* p) { return hn::PromoteTo(d32, hn::LoadU(d8, p)); };
    acc = hn::Add(acc, hn::Mul(pixel(tl), hn::Set(d32, q[0])));
    acc = hn::Add(acc, hn::Mul(pixel(bl), hn::Set(d32, q[1])));
    acc = hn::Add(acc, hn::Mul(pixel(tl + 3), hn::Set(d32, q[2])));
    acc_br = hn::Add(acc_br, hn::Mul(pixel(bl + 2), hn::Set(d32, q[3])));
  }
  acc = hn::Add(acc, hn::ShiftRightLanes<1>(d32, acc_br));
  const auto bytes = hn::DemoteTo(d8, hn::ShiftRight<W::kQ>(acc));
  uint8_t out[4];
  hn::StoreU(bytes, d8, out);
  std::memcpy(bgr, out, 3);
#endif
}

template <bool kImages, bool kLabels>
void walk(const W& w, uint8_t* bgr, uint8_t* mask) {
  constexpr uint32_t kOffsetMask = (1u << W::kOffsetBits) - 1;
  const uint8_t* count = w.tap_count;
  for (size_t p = 0; p < w.pixels; ++p) {
    const uint8_t n = count[p];
    if (n == 0 || n == W::kFootprint) {
      if constexpr (kImages) std::memcpy(bgr + 3 * p, n == 0 ? w.unobserved_colour : w.footprint_colour, 3);
      if constexpr (kLabels) mask[p] = kMaskUnobserved;
      continue;
    }
    // The source pixels of the pixel kPrefetchPixels ahead.
    if (p + W::kPrefetchPixels < w.pixels) {
      const size_t f = p + W::kPrefetchPixels;
      for (int k = 0; k < count[f] && count[f] != W::kFootprint; ++k) {
        const uint32_t fc = w.slot_code[f * W::kSlots + k], f_cam = fc >> W::kCameraShift, f_offset = fc & kOffsetMask;
        if constexpr (kImages) {
          const uint8_t* fs = w.image[f_cam] + 3 * static_cast<size_t>(f_offset);
          hwy::Prefetch(fs);
          hwy::Prefetch(fs + w.stride[f_cam]);
        }
        if constexpr (kLabels) hwy::Prefetch(w.label[f_cam] + f_offset);
      }
    }
    const uint32_t* code = w.slot_code + p * W::kSlots;
    if constexpr (kImages) blendPixel(w, code, w.slot_weight + p * W::kSlots * 4, n, bgr + 3 * p);
    if constexpr (kLabels) {
      uint32_t free_w = 0, all_w = 0;
      for (uint8_t k = 0; k < n; ++k) {
        const uint32_t cam = code[k] >> W::kCameraShift, offset = code[k] & kOffsetMask;
        const uint32_t rank = (code[k] >> W::kRankShift) & 3;
        all_w += rank;
        free_w += rank & w.free_bits[w.label[cam][offset + w.corner_delta[code[k] >> W::kCornerShift]]];
      }
      mask[p] = static_cast<uint8_t>(-static_cast<int>(2 * free_w > all_w));  // kMaskFree or kMaskObstacle
    }
  }
}

void WalkSurroundView(const W& w, uint8_t* bgr, uint8_t* mask) {
  if (bgr && mask) walk<true, true>(w, bgr, mask);
  else if (bgr) walk<true, false>(w, bgr, nullptr);
  else if (mask) walk<false, true>(w, nullptr, mask);
}

}  // namespace vilivo::internal::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vilivo::internal {

HWY_EXPORT(WalkSurroundView);

void walkSurroundView(const SurroundWalk& walk, uint8_t* bgr, uint8_t* mask) {
  HWY_DYNAMIC_DISPATCH(WalkSurroundView)(walk, bgr, mask);
}

}  // namespace vilivo::internal
#endif  // HWY_ONCE
