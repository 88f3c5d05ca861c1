#include "vilivo/frontend/exact_grey.h"

#include <emmintrin.h>
#include <tmmintrin.h>  // SSSE3, used behind a runtime check

#include <cstdint>

#include "vilivo/core/error.h"

namespace vilivo {

namespace {

constexpr int kShift = 15;
constexpr int kB = 3735, kG = 19235, kR = 9798;
static_assert(kB + kG + kR == 1 << kShift);

void rowScalar(const uint8_t* bgr, int n, uint8_t* grey) {
  for (int i = 0; i < n; ++i, bgr += 3)
    grey[i] = static_cast<uint8_t>((kB * bgr[0] + kG * bgr[1] + kR * bgr[2] + (1 << (kShift - 1))) >> kShift);
}

// Eight pixels (24 bytes) a step: (B, G) and (R, 1) as 16-bit pairs (pshufb), times (kB, kG) and
// (kR, 2^14) in pmaddwd, summed, shifted.
__attribute__((target("ssse3"))) void rowSsse3(const uint8_t* bgr, int n, uint8_t* grey) {
  constexpr char z = static_cast<char>(0x80);
  const __m128i bg_lo = _mm_setr_epi8(0, z, 1, z, 3, z, 4, z, 6, z, 7, z, 9, z, 10, z);
  const __m128i r_lo = _mm_setr_epi8(2, z, z, z, 5, z, z, z, 8, z, z, z, 11, z, z, z);
  const __m128i bg_hi = _mm_setr_epi8(4, z, 5, z, 7, z, 8, z, 10, z, 11, z, 13, z, 14, z);
  const __m128i r_hi = _mm_setr_epi8(6, z, z, z, 9, z, z, z, 12, z, z, z, 15, z, z, z);
  const __m128i one = _mm_set1_epi32(1 << 16);  // the 1 beside each R
  const __m128i w_bg = _mm_set1_epi32(kB | (kG << 16)), w_r = _mm_set1_epi32(kR | ((1 << (kShift - 1)) << 16));
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(bgr + 3 * i));      // pixels 0-4
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(bgr + 3 * i + 8));  // pixels 3-7
    const __m128i lo = _mm_add_epi32(_mm_madd_epi16(_mm_shuffle_epi8(a, bg_lo), w_bg),
                                     _mm_madd_epi16(_mm_or_si128(_mm_shuffle_epi8(a, r_lo), one), w_r));
    const __m128i hi = _mm_add_epi32(_mm_madd_epi16(_mm_shuffle_epi8(b, bg_hi), w_bg),
                                     _mm_madd_epi16(_mm_or_si128(_mm_shuffle_epi8(b, r_hi), one), w_r));
    const __m128i g16 = _mm_packs_epi32(_mm_srli_epi32(lo, kShift), _mm_srli_epi32(hi, kShift));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(grey + i), _mm_packus_epi16(g16, g16));
  }
  rowScalar(bgr + 3 * i, n - i, grey + i);
}

}  // namespace

void bgrToGrey(const cv::Mat& bgr, cv::Mat* grey, bool allow_ssse3) {
  VILIVO_CHECK_MSG(bgr.type() == CV_8UC3, "bgrToGrey: a CV_8UC3 image");
  VILIVO_CHECK(grey && grey->data != bgr.data);
  grey->create(bgr.size(), CV_8UC1);
  static const bool has_ssse3 = __builtin_cpu_supports("ssse3");
  const bool simd = allow_ssse3 && has_ssse3;
  for (int v = 0; v < bgr.rows; ++v) {
    if (simd) rowSsse3(bgr.ptr<uint8_t>(v), bgr.cols, grey->ptr<uint8_t>(v));
    else rowScalar(bgr.ptr<uint8_t>(v), bgr.cols, grey->ptr<uint8_t>(v));
  }
}

}  // namespace vilivo
