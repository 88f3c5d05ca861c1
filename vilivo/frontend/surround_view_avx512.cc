// SurroundView's walk over the images (and labels) in AVX-512, in a file of its own: compiled for
// the AVX-512 target (vilivo/core/avx512.h), called only where the CPU has it.
#include <immintrin.h>

#include <cstring>

#include "vilivo/core/avx512.h"
#include "vilivo/frontend/surround_view.h"

VILIVO_AVX512_BEGIN

namespace vilivo {

// The same for the images (and the labels) four pixels at a time in AVX-512, where the CPU has it
// and the rig has at most eight cameras: a pixel's two slots in one 128-bit lane, the eight slots'
// source rows gathered as 8 bytes each, then per lane what walk() does per tap, both slots' sums
// added before the right pixel is folded in: the same integer sums, so the same bytes; the labels'
// words and verdicts gathered the same way. Groups with a pixel on the footprint or on unseen
// ground go through walk().
template <bool kImages, bool kLabels>
void SurroundView::walkAvx512(const Sources& src, uint8_t* bgr, uint8_t* mask) const {
  static_assert(kImages || kLabels);
  const size_t n_px = static_cast<size_t>(size()) * size();
  constexpr uint32_t kOffsetMask = (1u << kOffsetBits) - 1;
  const uint8_t* const base0 = kImages ? src.image[0] : nullptr;
  alignas(64) int64_t image_rel[8] = {}, bottom_rel[8] = {};
  for (size_t i = 0; kImages && i < cameras_.size(); ++i) {
    image_rel[i] = static_cast<int64_t>(reinterpret_cast<uintptr_t>(src.image[i]) - reinterpret_cast<uintptr_t>(base0));
    bottom_rel[i] = static_cast<int64_t>(src.stride[i]) - 2;
  }
  // The labels by absolute address (their 4-byte words are found by aligning it down).
  alignas(64) int64_t label_abs[8] = {}, label_w[8] = {};
  if (kLabels)
    for (size_t i = 0; i < cameras_.size(); ++i) {
      label_abs[i] = static_cast<int64_t>(reinterpret_cast<uintptr_t>(src.label[i]));
      label_w[i] = cameras_[i].width;
    }
  const __m512i label_at = _mm512_load_si512(label_abs), label_width = _mm512_load_si512(label_w);
  const __m512i one = _mm512_set1_epi64(1), three = _mm512_set1_epi64(3);
  const __m256i byte = _mm256_set1_epi32(0xFF);
  const __m512i image_at = _mm512_load_si512(image_rel), bottom_at = _mm512_load_si512(bottom_rel);
  const __m512i offset_mask = _mm512_set1_epi64(kOffsetMask), zero = _mm512_setzero_si512();
  const __m512i half = _mm512_maskz_broadcast_i32x4(0xFFFF, _mm_setr_epi32(1 << (kQ - 1), 1 << (kQ - 1), 1 << (kQ - 1), 0));
  const __m128i pack12 = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  const uint8_t* count = tap_count_.data();
  size_t p = 0;
  for (; p + 4 <= n_px; p += 4) {
    uint32_t c4;
    std::memcpy(&c4, count + p, 4);
    // A zero byte (unseen) or an 0xFF byte (footprint) among the four counts.
    const auto has_zero = [](uint32_t x) { return ((x - 0x01010101u) & ~x & 0x80808080u) != 0; };
    if (has_zero(c4) || has_zero(~c4)) {
      walk<kImages, kLabels>(src, p, p + 4, bgr, mask);
      continue;
    }
    // The cache is asked for the source pixels of the pixel kPrefetchPixels ahead (both slots), as
    // walk() does: the four pixels of a group read neighbouring source pixels.
    if (p + kPrefetchPixels < n_px) {
      for (int k = 0; k < kSlots; ++k) {
        const uint32_t c = slot_code_[(p + kPrefetchPixels) * kSlots + k], cm = c >> kCameraShift, off = c & kOffsetMask;
        if constexpr (kImages) {
          const uint8_t* s = src.image[cm] + 3 * static_cast<size_t>(off);
          _mm_prefetch(reinterpret_cast<const char*>(s), _MM_HINT_T0);
          _mm_prefetch(reinterpret_cast<const char*>(s + src.stride[cm]), _MM_HINT_T0);
        }
        if constexpr (kLabels) _mm_prefetch(reinterpret_cast<const char*>(src.label[cm] + off), _MM_HINT_T0);
      }
    }
    const __m512i code = _mm512_cvtepu32_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(&slot_code_[p * kSlots])));
    const __m512i cam = _mm512_srli_epi64(code, kCameraShift);
    const __m512i offset = _mm512_and_si512(code, offset_mask);
    if constexpr (kImages) {
      const __m512i at = _mm512_add_epi64(_mm512_permutexvar_epi64(cam, image_at),
                                          _mm512_add_epi64(offset, _mm512_slli_epi64(offset, 1)));
      const __m512i top = _mm512_i64gather_epi64(at, base0, 1);
      const __m512i bottom = _mm512_srli_epi64(
          _mm512_i64gather_epi64(_mm512_add_epi64(at, _mm512_permutexvar_epi64(cam, bottom_at)), base0, 1), 16);
      const __m512i rows0 = _mm512_unpacklo_epi8(top, bottom), rows1 = _mm512_unpackhi_epi8(top, bottom);
      const __m512i w = _mm512_loadu_si512(&slot_weight_[p * kSlots * 4]);
      const __m512i acc_lo = _mm512_add_epi32(
          half, _mm512_add_epi32(_mm512_madd_epi16(_mm512_unpacklo_epi8(rows0, zero), _mm512_shuffle_epi32(w, _MM_PERM_BAAA)),
                                 _mm512_madd_epi16(_mm512_unpacklo_epi8(rows1, zero), _mm512_shuffle_epi32(w, _MM_PERM_DCCC))));
      const __m512i acc_hi =
          _mm512_add_epi32(_mm512_madd_epi16(_mm512_unpackhi_epi8(rows0, zero), _mm512_shuffle_epi32(w, _MM_PERM_BBBB)),
                           _mm512_madd_epi16(_mm512_unpackhi_epi8(rows1, zero), _mm512_shuffle_epi32(w, _MM_PERM_DDDD)));
      const __m512i acc = _mm512_add_epi32(acc_lo, _mm512_or_si512(_mm512_bsrli_epi128(acc_lo, 12), _mm512_bslli_epi128(acc_hi, 4)));
      const __m128i bytes = _mm512_maskz_cvtepi32_epi8(0xFFFF, _mm512_srli_epi32(acc, kQ));
      _mm_mask_storeu_epi8(bgr + 3 * p, 0x0FFF, _mm_shuffle_epi8(bytes, pack12));
    }
    if constexpr (kLabels) {
      // Each slot's label: the aligned 4 bytes holding it (never across a page), shifted down;
      // its verdict from the free-class table; per pixel the sums of its two slots' ranks.
      const __m512i corner = _mm512_srli_epi64(code, kCornerShift);
      const __m512i right = _mm512_and_si512(corner, one), lower = _mm512_and_si512(_mm512_srli_epi64(corner, 1), one);
      const __m512i nearest = _mm512_add_epi64(
          _mm512_add_epi64(_mm512_permutexvar_epi64(cam, label_at), offset),
          _mm512_add_epi64(right, _mm512_and_si512(_mm512_permutexvar_epi64(cam, label_width), _mm512_sub_epi64(zero, lower))));
      const __m512i misalign = _mm512_and_si512(nearest, three);
      const __m256i word = _mm512_i64gather_epi32(_mm512_sub_epi64(nearest, misalign), nullptr, 1);
      const __m256i label = _mm256_and_si256(
          _mm256_srlv_epi32(word, _mm512_maskz_cvtepi64_epi32(0xFF, _mm512_slli_epi64(misalign, 3))), byte);
      const __m256i code8 = _mm512_maskz_cvtepi64_epi32(0xFF, code);
      const __m256i rank = _mm256_and_si256(_mm256_srli_epi32(code8, kRankShift), _mm256_set1_epi32(3));
      const __m256i free_rank = _mm256_and_si256(rank, _mm256_i32gather_epi32(reinterpret_cast<const int*>(src.free_bits), label, 4));
      // [all p0, all p1, free p0, free p1 | all p2, all p3, free p2, free p3], then all and free apart.
      const __m256i sums = _mm256_permutevar8x32_epi32(_mm256_hadd_epi32(rank, free_rank), _mm256_setr_epi32(2, 3, 6, 7, 0, 1, 4, 5));
      const __m128i free_sum = _mm256_castsi256_si128(sums), all_sum = _mm256_extracti128_si256(sums, 1);
      const __m128i verdict = _mm_cmpgt_epi32(_mm_add_epi32(free_sum, free_sum), all_sum);  // kMaskFree or kMaskObstacle
      const uint32_t four = static_cast<uint32_t>(_mm_cvtsi128_si32(_mm_packs_epi16(_mm_packs_epi32(verdict, verdict), verdict)));
      std::memcpy(mask + p, &four, 4);
    }
  }
  walk<kImages, kLabels>(src, p, n_px, bgr, mask);
}

template void SurroundView::walkAvx512<true, true>(const Sources&, uint8_t*, uint8_t*) const;
template void SurroundView::walkAvx512<true, false>(const Sources&, uint8_t*, uint8_t*) const;
template void SurroundView::walkAvx512<false, true>(const Sources&, uint8_t*, uint8_t*) const;

}  // namespace vilivo

VILIVO_AVX512_END
