// SurroundView's table walk, once for every SIMD target (Highway's foreach_target): per bird's-eye
// pixel the bilinear blend of its two taps in 32-bit integer sums, so every target gives the same
// bytes (the sums are exact; the order of the additions does not matter).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vilivo/frontend/surround_view_walk.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include <cstdint>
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

#if HWY_TARGET != HWY_SCALAR
// The images' blend of a vector of pixels that all have taps (one or two; an empty second slot
// has zero weights), a pixel a lane: each slot's four source pixels gathered as 4 bytes at their
// offsets from the first camera's image (the bottom-right one as the 4 bytes that end with it,
// shifted down), each channel's byte times its Q14 weight summed in 32 bits, the sums narrowed and
// interleaved back to BGR. The same integer sums as blendPixel, so the same bytes.
HWY_INLINE void blendLanes(const W& w, const int32_t* image_offset, const int32_t* image_stride, size_t p,
                           uint8_t* bgr) {
  constexpr uint32_t kOffsetMask = (1u << W::kOffsetBits) - 1;
  const hn::ScalableTag<uint32_t> du;
  const hn::RebindToSigned<decltype(du)> di;
  const hn::Rebind<uint8_t, decltype(du)> d8;
  using VU = hn::Vec<decltype(du)>;
  VU code[2], weight[4];
  hn::LoadInterleaved2(du, w.slot_code + p * W::kSlots, code[0], code[1]);
  // Per pixel 8 weights (2 slots x TL, BL, TR, BR) as 4 words of two: (TL | BL << 16), (TR | BR << 16).
  hn::LoadInterleaved4(du, reinterpret_cast<const uint32_t*>(w.slot_weight + p * W::kSlots * 4), weight[0], weight[1],
                       weight[2], weight[3]);
  const int32_t* base = reinterpret_cast<const int32_t*>(w.image[0]);
  const VU low16 = hn::Set(du, 0xFFFFu), byte = hn::Set(du, 0xFFu);
  VU acc[3];
  for (int c = 0; c < 3; ++c) acc[c] = hn::Set(du, 1u << (W::kQ - 1));
  for (int k = 0; k < W::kSlots; ++k) {
    const auto cam = hn::BitCast(di, hn::ShiftRight<W::kCameraShift>(code[k]));
    const auto tl = hn::Add(hn::GatherIndex(di, image_offset, cam),
                            hn::Mul(hn::BitCast(di, hn::And(code[k], hn::Set(du, kOffsetMask))), hn::Set(di, 3)));
    const auto bl = hn::Add(tl, hn::GatherIndex(di, image_stride, cam));
    const VU px[4] = {hn::BitCast(du, hn::GatherOffset(di, base, tl)),
                      hn::BitCast(du, hn::GatherOffset(di, base, bl)),
                      hn::BitCast(du, hn::GatherOffset(di, base, hn::Add(tl, hn::Set(di, 3)))),
                      hn::ShiftRight<8>(hn::BitCast(du, hn::GatherOffset(di, base, hn::Add(bl, hn::Set(di, 2)))))};
    const VU q[4] = {hn::And(weight[2 * k], low16), hn::ShiftRight<16>(weight[2 * k]),
                     hn::And(weight[2 * k + 1], low16), hn::ShiftRight<16>(weight[2 * k + 1])};
    for (int j = 0; j < 4; ++j) {
      acc[0] = hn::Add(acc[0], hn::Mul(hn::And(px[j], byte), q[j]));
      acc[1] = hn::Add(acc[1], hn::Mul(hn::And(hn::ShiftRight<8>(px[j]), byte), q[j]));
      acc[2] = hn::Add(acc[2], hn::Mul(hn::And(hn::ShiftRight<16>(px[j]), byte), q[j]));
    }
  }
  const auto narrow = [&](VU v) { return hn::DemoteTo(d8, hn::BitCast(di, hn::ShiftRight<W::kQ>(v))); };
  hn::StoreInterleaved3(narrow(acc[0]), narrow(acc[1]), narrow(acc[2]), d8, bgr + 3 * p);
}
#endif

// Pixel p's labels: the verdict of its taps' labels by their ranks.
HWY_INLINE uint8_t labelVerdict(const W& w, size_t p, int taps) {
  constexpr uint32_t kOffsetMask = (1u << W::kOffsetBits) - 1;
  const uint32_t* code = w.slot_code + p * W::kSlots;
  uint32_t free_w = 0, all_w = 0;
  for (int k = 0; k < taps; ++k) {
    const uint32_t cam = code[k] >> W::kCameraShift, offset = code[k] & kOffsetMask;
    const uint32_t rank = (code[k] >> W::kRankShift) & 3;
    all_w += rank;
    free_w += rank & w.free_bits[w.label[cam][offset + w.corner_delta[code[k] >> W::kCornerShift]]];
  }
  return static_cast<uint8_t>(-static_cast<int>(2 * free_w > all_w));  // kMaskFree or kMaskObstacle
}

// The source pixels of pixel f (kPrefetchPixels ahead) asked of the cache.
template <bool kImages, bool kLabels>
HWY_INLINE void prefetchPixel(const W& w, size_t f) {
  constexpr uint32_t kOffsetMask = (1u << W::kOffsetBits) - 1;
  const uint8_t n = w.tap_count[f];
  for (int k = 0; k < n && n != W::kFootprint; ++k) {
    const uint32_t fc = w.slot_code[f * W::kSlots + k], f_cam = fc >> W::kCameraShift, f_offset = fc & kOffsetMask;
    if constexpr (kImages) {
      const uint8_t* fs = w.image[f_cam] + 3 * static_cast<size_t>(f_offset);
      hwy::Prefetch(fs);
      hwy::Prefetch(fs + w.stride[f_cam]);
    }
    if constexpr (kLabels) hwy::Prefetch(w.label[f_cam] + f_offset);
  }
}

template <bool kImages, bool kLabels>
void walk(const W& w, uint8_t* bgr, uint8_t* mask) {
  const uint8_t* count = w.tap_count;
  // One pixel: the footprint and unseen ground, or its taps.
  const auto pixel = [&](size_t p) {
    const uint8_t n = count[p];
    if (n == 0 || n == W::kFootprint) {
      if constexpr (kImages) std::memcpy(bgr + 3 * p, n == 0 ? w.unobserved_colour : w.footprint_colour, 3);
      if constexpr (kLabels) mask[p] = kMaskUnobserved;
      return;
    }
    if (p + W::kPrefetchPixels < w.pixels) prefetchPixel<kImages, kLabels>(w, p + W::kPrefetchPixels);
    if constexpr (kImages) blendPixel(w, w.slot_code + p * W::kSlots, w.slot_weight + p * W::kSlots * 4, n, bgr + 3 * p);
    if constexpr (kLabels) mask[p] = labelVerdict(w, p, n);
  };
  size_t p = 0;
#if HWY_TARGET != HWY_SCALAR
  // The images a vector of pixels at a time where every camera image lies within 2 GB of the first
  // (32-bit gather offsets) and no pixel of the group is on the footprint or unseen.
  const hn::ScalableTag<uint32_t> du;
  const hn::Rebind<uint8_t, decltype(du)> d8;
  const size_t lanes = hn::Lanes(du);
  bool gathers = kImages && lanes >= 4;
  HWY_ALIGN int32_t image_offset[1 << W::kCameraBits] = {}, image_stride[1 << W::kCameraBits] = {};
  for (int i = 0; gathers && i < (1 << W::kCameraBits) && w.image[i]; ++i) {
    const int64_t rel = static_cast<int64_t>(reinterpret_cast<uintptr_t>(w.image[i])) -
                        static_cast<int64_t>(reinterpret_cast<uintptr_t>(w.image[0]));
    const int64_t reach = 3 * (int64_t{1} << W::kOffsetBits) + 2 * static_cast<int64_t>(w.stride[i]);
    gathers = rel - reach > INT32_MIN && rel + reach < INT32_MAX && w.stride[i] < (size_t{1} << 30);
    image_offset[i] = static_cast<int32_t>(rel);
    image_stride[i] = static_cast<int32_t>(w.stride[i]);
  }
  if (gathers) {
    const auto unseen = hn::Zero(d8), footprint = hn::Set(d8, W::kFootprint);
    for (; p + lanes <= w.pixels; p += lanes) {
      const auto n = hn::LoadU(d8, count + p);
      if (!hn::AllFalse(d8, hn::Or(hn::Eq(n, unseen), hn::Eq(n, footprint)))) {
        for (size_t k = p; k < p + lanes; ++k) pixel(k);
        continue;
      }
      for (size_t k = p; k < p + lanes && k + W::kPrefetchPixels < w.pixels; ++k)
        prefetchPixel<kImages, kLabels>(w, k + W::kPrefetchPixels);
      blendLanes(w, image_offset, image_stride, p, bgr);
      if constexpr (kLabels)
        for (size_t k = p; k < p + lanes; ++k) mask[k] = labelVerdict(w, k, count[k]);
    }
  }
#endif
  for (; p < w.pixels; ++p) pixel(p);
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
