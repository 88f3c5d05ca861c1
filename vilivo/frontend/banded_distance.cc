#include "vilivo/frontend/banded_distance.h"

#include <emmintrin.h>
#include <immintrin.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "vilivo/core/avx512.h"
#include "vilivo/core/error.h"

namespace vilivo {

namespace {

// Squared distances in 16-bit lanes: (band + 1)^2 + band^2 must stay below 2^15.
constexpr int kMaxSimdBand = 127;

cv::Mat distanceThroughOpenCV(const cv::Mat& binary, int band_px) {
  const cv::Mat non_zero = binary != 0;
  cv::Mat zero, d_non_zero, d_zero;
  cv::bitwise_not(non_zero, zero);
  cv::distanceTransform(non_zero, d_non_zero, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::distanceTransform(zero, d_zero, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const float band = static_cast<float>(band_px);
  const float far = std::sqrt(static_cast<float>(band_px * band_px + 1));
  cv::Mat out(binary.size(), CV_32FC1);
  for (int v = 0; v < binary.rows; ++v) {
    const uint8_t* b = non_zero.ptr<uint8_t>(v);
    const float* dn = d_non_zero.ptr<float>(v);
    const float* dz = d_zero.ptr<float>(v);
    float* o = out.ptr<float>(v);
    for (int u = 0; u < binary.cols; ++u) {
      const float d = b[u] ? dn[u] : dz[u];
      o[u] = d > band ? far : d;
    }
  }
  return out;
}

// One row's squared distances to the other kind: per pixel the minimum of dx^2 + column^2 over
// |dx| <= R in the padded rows of squared column distances (sq_nz for the zero pixels, sq_z for
// the non-zero ones; each row padded by R on both sides), capped at R^2 + 1, then the square
// root. Eight pixels at a time; chunks of one kind need one window.
void windowRowSse2(const int16_t* sq_nz, const int16_t* sq_z, const uint8_t* row_in, int cols, int R,
                   const __m128i* dx_sq, float* row_out) {
  const __m128i zero8 = _mm_setzero_si128();
  const __m128i limit = _mm_set1_epi16(static_cast<int16_t>(R * R + 1));
  for (int x = 0; x < cols; x += 8) {
    const __m128i kind_nz = _mm_xor_si128(
        _mm_cmpeq_epi16(_mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&row_in[x])), zero8),
                        zero8),
        _mm_set1_epi16(-1));
    const int m = _mm_movemask_epi8(kind_nz);
    auto window = [&](const int16_t* sq) {
      const int16_t* c = sq + R + x;
      __m128i acc = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c));
      for (int dx = 1; dx <= R; ++dx) {
        const __m128i dd = dx_sq[dx];
        acc = _mm_min_epi16(acc, _mm_add_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(c - dx)), dd));
        acc = _mm_min_epi16(acc, _mm_add_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(c + dx)), dd));
      }
      return acc;
    };
    __m128i d2;
    if (m == 0xFFFF) {
      d2 = window(sq_z);
    } else if (m == 0) {
      d2 = window(sq_nz);
    } else {
      const __m128i a = window(sq_z), b = window(sq_nz);
      d2 = _mm_or_si128(_mm_and_si128(kind_nz, a), _mm_andnot_si128(kind_nz, b));
    }
    d2 = _mm_min_epi16(d2, limit);
    _mm_storeu_ps(&row_out[x], _mm_sqrt_ps(_mm_cvtepi32_ps(_mm_unpacklo_epi16(d2, zero8))));
    _mm_storeu_ps(&row_out[x + 4], _mm_sqrt_ps(_mm_cvtepi32_ps(_mm_unpackhi_epi16(d2, zero8))));
  }
}

VILIVO_AVX512 inline __m512i window32(const int16_t* c, int R) {
  __m512i acc = _mm512_loadu_si512(c);
  for (int dx = 1; dx <= R; ++dx) {
    const __m512i dd = _mm512_set1_epi16(static_cast<int16_t>(dx * dx));
    acc = _mm512_min_epi16(acc, _mm512_add_epi16(_mm512_loadu_si512(c - dx), dd));
    acc = _mm512_min_epi16(acc, _mm512_add_epi16(_mm512_loadu_si512(c + dx), dd));
  }
  return acc;
}

// The same 32 pixels at a time (the same integer minima, the same IEEE square roots).
VILIVO_AVX512 void windowRowAvx512(const int16_t* sq_nz, const int16_t* sq_z, const uint8_t* row_in,
                                   int cols, int R, float* row_out) {
  const __m512i limit = _mm512_set1_epi16(static_cast<int16_t>(R * R + 1));
  for (int x = 0; x < cols; x += 32) {
    const __m256i bytes = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&row_in[x]));
    const __mmask32 kind_nz = _mm256_test_epi8_mask(bytes, bytes);
    const int16_t *c_nz = sq_nz + R + x, *c_z = sq_z + R + x;
    __m512i d2;
    if (kind_nz == 0xFFFFFFFFu) d2 = window32(c_z, R);
    else if (kind_nz == 0) d2 = window32(c_nz, R);
    else d2 = _mm512_mask_blend_epi16(kind_nz, window32(c_nz, R), window32(c_z, R));
    d2 = _mm512_min_epi16(d2, limit);
    // The maskz forms, all lanes on: the plain ones trip GCC 12's -Wmaybe-uninitialized (bug 105593).
    const __m512i lo = _mm512_maskz_cvtepu16_epi32(0xFFFF, _mm512_maskz_extracti64x4_epi64(0xF, d2, 0));
    const __m512i hi = _mm512_maskz_cvtepu16_epi32(0xFFFF, _mm512_maskz_extracti64x4_epi64(0xF, d2, 1));
    _mm512_storeu_ps(&row_out[x], _mm512_maskz_sqrt_ps(0xFFFF, _mm512_maskz_cvtepi32_ps(0xFFFF, lo)));
    _mm512_storeu_ps(&row_out[x + 16], _mm512_maskz_sqrt_ps(0xFFFF, _mm512_maskz_cvtepi32_ps(0xFFFF, hi)));
  }
}

}  // namespace

cv::Mat distanceToOtherKind(const cv::Mat& binary, int band_px, bool allow_avx512) {
  VILIVO_CHECK(binary.type() == CV_8UC1);
  VILIVO_CHECK(band_px >= 1);
  if (binary.empty()) return cv::Mat(binary.size(), CV_32FC1);
  if (band_px > kMaxSimdBand) return distanceThroughOpenCV(binary, band_px);

  const int rows = binary.rows, cols = binary.cols, R = band_px;
  const int stride = (cols + 15) / 16 * 16;
  const bool avx512 = allow_avx512 && cpuHasAvx512();
  const int cols32 = (cols + 31) / 32 * 32;  // the row buffers' width, for 32 lanes
  // Per column, the distance to the nearest non-zero (g_nz) and zero (g_z) pixel, capped at R + 1:
  // here the downward sweep (the nearest above or on the row), the upward one below.
  std::vector<uint8_t> g_nz(static_cast<size_t>(rows) * stride), g_z(g_nz.size());
  std::vector<uint8_t> row_in(cols32, 0);
  const __m128i cap = _mm_set1_epi8(static_cast<char>(R + 1)), one = _mm_set1_epi8(1),
                zero8 = _mm_setzero_si128();
  {
    __m128i* pnz = nullptr;
    __m128i* pz = nullptr;
    for (int v = 0; v < rows; ++v) {
      std::memcpy(row_in.data(), binary.ptr<uint8_t>(v), cols);
      auto* nz = reinterpret_cast<__m128i*>(&g_nz[static_cast<size_t>(v) * stride]);
      auto* z = reinterpret_cast<__m128i*>(&g_z[static_cast<size_t>(v) * stride]);
      for (int k = 0; k < stride / 16; ++k) {
        const __m128i is_zero =
            _mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(&row_in[16 * k])), zero8);
        const __m128i up_nz = v ? _mm_min_epu8(_mm_adds_epu8(_mm_loadu_si128(pnz + k), one), cap) : cap;
        const __m128i up_z = v ? _mm_min_epu8(_mm_adds_epu8(_mm_loadu_si128(pz + k), one), cap) : cap;
        _mm_storeu_si128(nz + k, _mm_and_si128(is_zero, up_nz));
        _mm_storeu_si128(z + k, _mm_andnot_si128(is_zero, up_z));
      }
      pnz = nz;
      pz = z;
    }
  }

  // Bottom to top: the upward sweep finishes a row of the columns, then (while that row is in
  // the cache) the minimum of dx^2 + column^2 over the window, in padded rows of squares whose
  // pads (outside the image) are (R + 1)^2: never nearer than the band.
  const int16_t far_sq = static_cast<int16_t>((R + 1) * (R + 1));
  std::vector<int16_t> sq_nz(R + cols32 + R, far_sq), sq_z(sq_nz.size(), far_sq);
  std::vector<float> row_out(cols32);
  __m128i dx_sq[kMaxSimdBand + 1];
  for (int dx = 0; dx <= R; ++dx) dx_sq[dx] = _mm_set1_epi16(static_cast<int16_t>(dx * dx));
  cv::Mat out(rows, cols, CV_32FC1);
  for (int v = rows - 1; v >= 0; --v) {
    uint8_t* nz = &g_nz[static_cast<size_t>(v) * stride];
    uint8_t* z = &g_z[static_cast<size_t>(v) * stride];
    if (v + 1 < rows)
      for (int k = 0; k < stride; k += 16) {
        auto* a = reinterpret_cast<__m128i*>(nz + k);
        auto* b = reinterpret_cast<__m128i*>(z + k);
        _mm_storeu_si128(a, _mm_min_epu8(_mm_loadu_si128(a), _mm_adds_epu8(_mm_loadu_si128(a + stride / 16), one)));
        _mm_storeu_si128(b, _mm_min_epu8(_mm_loadu_si128(b), _mm_adds_epu8(_mm_loadu_si128(b + stride / 16), one)));
      }
    // g_nz and g_z have `stride` >= cols8 entries a row; only the first cols are squared in.
    int u = 0;
    for (; u + 8 <= cols; u += 8) {
      const __m128i a = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(nz + u)), zero8);
      const __m128i b = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(z + u)), zero8);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(&sq_nz[R + u]), _mm_mullo_epi16(a, a));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(&sq_z[R + u]), _mm_mullo_epi16(b, b));
    }
    for (; u < cols; ++u) {
      sq_nz[R + u] = static_cast<int16_t>(nz[u] * nz[u]);
      sq_z[R + u] = static_cast<int16_t>(z[u] * z[u]);
    }
    std::memcpy(row_in.data(), binary.ptr<uint8_t>(v), cols);
    if (avx512)
      windowRowAvx512(sq_nz.data(), sq_z.data(), row_in.data(), cols, R, row_out.data());
    else
      windowRowSse2(sq_nz.data(), sq_z.data(), row_in.data(), cols, R, dx_sq, row_out.data());
    std::memcpy(out.ptr<float>(v), row_out.data(), sizeof(float) * cols);
  }
  return out;
}

void refreshDistanceToOtherKind(const cv::Mat& binary, int band_px, const cv::Rect& changed, cv::Mat* dist) {
  VILIVO_CHECK(dist && dist->type() == CV_32FC1 && dist->size() == binary.size());
  const cv::Rect image(0, 0, binary.cols, binary.rows);
  const auto grow = [&](const cv::Rect& r) {
    return cv::Rect(r.x - band_px, r.y - band_px, r.width + 2 * band_px, r.height + 2 * band_px) & image;
  };
  if ((changed & image).empty()) return;
  const cv::Rect affected = grow(changed & image);
  const cv::Rect crop = grow(affected);
  const cv::Mat fresh = distanceToOtherKind(binary(crop), band_px);
  fresh(affected - crop.tl()).copyTo((*dist)(affected));
}

}  // namespace vilivo
