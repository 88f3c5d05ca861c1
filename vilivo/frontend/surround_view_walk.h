// The walk over SurroundView's table behind render() and labelsToMask(), in a file of its own:
// a Highway kernel (vilivo/core/simd.h) compiled for every SIMD target, the same bytes on each.
#pragma once

#include <cstddef>
#include <cstdint>

namespace vilivo::internal {

// The table: two tap slots per bird's-eye pixel (a pixel with one tap has a second of zero weight
// on the same pixels; the footprint and unseen ground have two such), in two arrays. A slot's
// `code`, from the top: the camera (4 bits); which of the four pixels is the nearest, for the
// labels (2 bits: right + 2 * lower); the tap's rank against the pixel's other tap by Q15 blend
// weight, which alone decides the labels' verdict (2 bits: 2 above, 1 level, 0 below; 2 alone, 0
// for an empty slot); the pixel offset of the top-left source pixel in a continuous image (24
// bits). Its four bilinear weights, Q14 with the blend folded in (the weights of a pixel's slots
// sum to exactly 1 << 14), in column order: top-left, bottom-left, top-right, bottom-right.
struct SurroundWalk {
  static constexpr int kOffsetBits = 24;
  static constexpr int kRankShift = 24;
  static constexpr int kCornerShift = 26;
  static constexpr int kCameraShift = 28;
  static constexpr int kCameraBits = 4;
  static constexpr int kSlots = 2;
  static constexpr size_t kPrefetchPixels = 32;  // pixels ahead whose source pixels are prefetched
  static constexpr int kQ = 14;                  // fixed-point bits of the bilinear-blend weights
  static constexpr uint8_t kFootprint = 0xFF;    // tap_count marker

  // The table (SurroundView's).
  const uint8_t* tap_count = nullptr;     // per bird's-eye pixel, row-major: 0 unseen, kFootprint
  const uint32_t* slot_code = nullptr;    // kSlots per pixel
  const uint16_t* slot_weight = nullptr;  // 4 per slot
  size_t pixels = 0;
  uint8_t footprint_colour[3] = {};
  uint8_t unobserved_colour[3] = {};

  // One frame: the images and label images, as the walk reads them (null: that half is skipped).
  const uint8_t* image[1 << kCameraBits] = {};
  size_t stride[1 << kCameraBits] = {};  // bytes a row of a camera image
  const uint8_t* label[1 << kCameraBits] = {};
  uint32_t free_bits[256] = {};          // all ones for a free class: verdicts summed without a branch
  // Pixels from a tap's top-left to its nearest, by the code's camera and corner (code >> kCornerShift).
  uint32_t corner_delta[4 << kCameraBits] = {};
};

// Per bird's-eye pixel its taps: into `bgr` (when not null) the bilinear blend of the images, into
// `mask` (when not null) the blended verdict of the labels (kMaskFree or kMaskObstacle), and the
// footprint and unseen colours (kMaskUnobserved) where there are no taps.
void walkSurroundView(const SurroundWalk& walk, uint8_t* bgr, uint8_t* mask);

}  // namespace vilivo::internal
