// SurroundView's table walk, once for every SIMD target (Highway's foreach_target): per bird's-eye
// pixel the bilinear blend of its two taps in 32-bit integer sums, so every target gives the same
// bytes (the sums are exact; the order of the additions does not matter).
#include "vilivo/frontend/surround_view_walk.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vilivo/frontend/surround_view_walk.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include <cstdint>
#include <cstring>

#include "vilivo/frontend/surround_view.h"  // kMaskUnobserved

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
// The images' blend of a vector's worth of pixels that all have taps (one or two; an empty second
// slot has zero weights), one pixel per 128-bit block: its two slots' source rows gathered as 8
// bytes each at their offsets from the first camera's image (the bottom row as the 8 bytes that end
// with its six, shifted down), the top and bottom bytes interleaved and widened to 16 bits,
// [B0 B0' G0 G0' R0 R0' B1 B1'] and [G1 G1' R1 R1' ...], times the column weights [l l l r] and
// [r r r r] (l = top-left, bottom-left; r = top-right, bottom-right) in pairs; both slots' sums
// added before the right pixel's B is moved to lane 0 and its G and R to lanes 1 and 2. The same
// integer sums as blendPixel, so the same bytes. Writes up to 4 bytes a pixel past the group (the
// next pixels', written after it): the caller keeps two pixels after the group.
HWY_INLINE void blendBlocks(const W& w, int cameras, const int64_t* image_offset, const int64_t* bottom_offset,
                            size_t p, uint8_t* bgr) {
  constexpr uint32_t kOffsetMask = (1u << W::kOffsetBits) - 1;
  const hn::ScalableTag<int32_t> d32;
  const hn::Repartition<int64_t, decltype(d32)> d64;
  const hn::Rebind<uint32_t, decltype(d64)> dcode;  // a slot's code a 64-bit lane
  const hn::Repartition<uint8_t, decltype(d32)> d8;
  const hn::Repartition<int16_t, decltype(d32)> d16;
  const hn::Repartition<uint16_t, decltype(d32)> du16;
  const hn::Rebind<uint8_t, decltype(d32)> dout;
  const size_t pixels = hn::Lanes(d32) / 4;
  const auto code = hn::BitCast(d64, hn::PromoteTo(hn::RebindToUnsigned<decltype(d64)>(),
                                                   hn::LoadU(dcode, w.slot_code + p * W::kSlots)));
  const auto cam = hn::ShiftRight<W::kCameraShift>(code);
  const auto offset = hn::And(code, hn::Set(d64, int64_t{kOffsetMask}));
  // The camera's image and row below: a lane permutation where the vector holds every camera's
  // (cheaper than two more gathers), comparisons otherwise.
  auto image_at = hn::Zero(d64), below = hn::Zero(d64);
  if (static_cast<size_t>(cameras) <= hn::Lanes(d64)) {
    const auto index = hn::IndicesFromVec(d64, cam);
    image_at = hn::TableLookupLanes(hn::LoadU(d64, image_offset), index);
    below = hn::TableLookupLanes(hn::LoadU(d64, bottom_offset), index);
  } else {
    for (int i = 0; i < cameras; ++i) {
      const auto is_i = hn::Eq(cam, hn::Set(d64, int64_t{i}));
      image_at = hn::IfThenElse(is_i, hn::Set(d64, image_offset[i]), image_at);
      below = hn::IfThenElse(is_i, hn::Set(d64, bottom_offset[i]), below);
    }
  }
  const auto at = hn::Add(image_at, hn::Add(offset, hn::ShiftLeft<1>(offset)));
  const int64_t* base = reinterpret_cast<const int64_t*>(w.image[0]);
  const auto top = hn::BitCast(d8, hn::GatherOffset(d64, base, at));
  const auto bottom = hn::BitCast(
      d8, hn::ShiftRight<16>(hn::BitCast(hn::RebindToUnsigned<decltype(d64)>(),
                                         hn::GatherOffset(d64, base, hn::Add(at, below)))));
  const auto rows0 = hn::InterleaveLower(d8, top, bottom), rows1 = hn::InterleaveUpper(d8, top, bottom);
  // Per block the weights (TL | BL << 16, TR | BR << 16) of slot 0, then of slot 1: lanes A B C D.
  const auto q = hn::BitCast(d32, hn::LoadU(du16, w.slot_weight + p * W::kSlots * 4));
  const auto lane3 = hn::Eq(hn::And(hn::Iota(d32, 0), hn::Set(d32, 3)), hn::Set(d32, 3));
  const auto a = hn::Broadcast<0>(q), b = hn::Broadcast<1>(q), c = hn::Broadcast<2>(q), dd = hn::Broadcast<3>(q);
  const auto widened = [&](auto lo, auto v) {
    const auto zero = hn::Zero(d8);
    return hn::BitCast(d16, lo ? hn::ZipLower(du16, v, zero) : hn::ZipUpper(du16, v, zero));
  };
  const auto pairs = [&](hn::Vec<decltype(d16)> x, hn::Vec<decltype(d32)> weights) {
    auto odd = hn::Zero(d32);
    const auto even = hn::ReorderWidenMulAccumulate(d32, x, hn::BitCast(d16, weights), hn::Zero(d32), odd);
    return hn::RearrangeToOddPlusEven(even, odd);  // lane i: x[2i] w[2i] + x[2i+1] w[2i+1]
  };
  const auto half = hn::IfThenZeroElse(lane3, hn::Set(d32, 1 << (W::kQ - 1)));
  const auto acc_lo = hn::Add(half, hn::Add(pairs(widened(true, rows0), hn::IfThenElse(lane3, b, a)),
                                            pairs(widened(true, rows1), hn::IfThenElse(lane3, dd, c))));
  const auto acc_hi = hn::Add(pairs(widened(false, rows0), b), pairs(widened(false, rows1), dd));
  const auto acc = hn::Add(acc_lo, hn::Or(hn::ShiftRightBytes<12>(d32, acc_lo), hn::ShiftLeftBytes<4>(d32, acc_hi)));
  // The sums are at most 255 << kQ: truncated to bytes, 4 a pixel, the pixels' 3 moved together.
  const auto bytes = hn::TruncateTo(dout, hn::BitCast(hn::RebindToUnsigned<decltype(d32)>(), hn::ShiftRight<W::kQ>(acc)));
  if (pixels <= 4) {
    HWY_ALIGN static constexpr uint8_t kPack[16] = {0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 0x80, 0x80, 0x80, 0x80};
    hn::StoreU(hn::TableLookupBytesOr0(bytes, hn::LoadU(dout, kPack)), dout, bgr + 3 * p);
  } else {
    HWY_ALIGN uint8_t out[hn::MaxLanes(dout)];
    hn::Store(bytes, dout, out);
    for (size_t k = 0; k < pixels; ++k) std::memcpy(bgr + 3 * (p + k), out + 4 * k, 4);
  }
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
  // The images a vector's worth of pixels at a time (a pixel a 128-bit block) where no pixel of the
  // group is on the footprint or unseen.
  const hn::ScalableTag<int32_t> d32;
  const size_t pixels = hn::Lanes(d32) / 4;
  const hn::CappedTag<uint8_t, hn::MaxLanes(d32) / 4> dcount;
  HWY_ALIGN int64_t image_offset[1 << W::kCameraBits] = {}, bottom_offset[1 << W::kCameraBits] = {};
  int cameras = 0;
  for (int i = 0; kImages && i < (1 << W::kCameraBits) && w.image[i]; ++i, ++cameras) {
    image_offset[i] = static_cast<int64_t>(reinterpret_cast<uintptr_t>(w.image[i])) -
                      static_cast<int64_t>(reinterpret_cast<uintptr_t>(w.image[0]));
    bottom_offset[i] = static_cast<int64_t>(w.stride[i]) - 2;
  }
  // Four pixels a vector (AVX-512) or more; with fewer, blendPixel is as fast or faster on the odometry's
  // cold frames (AVX2: 1.17 against 1.29 ms a frame in vilivo_odometry_bench; emulated gathers on
  // 128-bit targets are slower still).
  if (kImages && pixels >= 4) {
    const auto unseen = hn::Zero(dcount), footprint = hn::Set(dcount, W::kFootprint);
    for (; p + pixels + 2 <= w.pixels; p += pixels) {  // two pixels after the group: blendBlocks writes into them
      const auto n = hn::LoadU(dcount, count + p);
      if (!hn::AllFalse(dcount, hn::Or(hn::Eq(n, unseen), hn::Eq(n, footprint)))) {
        for (size_t k = p; k < p + pixels; ++k) pixel(k);
        continue;
      }
      // The group's pixels read neighbouring source pixels: the first one's ahead are asked for.
      if (p + W::kPrefetchPixels < w.pixels) prefetchPixel<kImages, kLabels>(w, p + W::kPrefetchPixels);
      blendBlocks(w, cameras, image_offset, bottom_offset, p, bgr);
      if constexpr (kLabels)
        for (size_t k = p; k < p + pixels; ++k) mask[k] = labelVerdict(w, k, count[k]);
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
