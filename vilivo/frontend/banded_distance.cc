#include "vilivo/frontend/banded_distance.h"

#include <emmintrin.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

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

}  // namespace

cv::Mat distanceToOtherKind(const cv::Mat& binary, int band_px) {
  VILIVO_CHECK(binary.type() == CV_8UC1);
  VILIVO_CHECK(band_px >= 1);
  if (binary.empty()) return cv::Mat(binary.size(), CV_32FC1);
  if (band_px > kMaxSimdBand) return distanceThroughOpenCV(binary, band_px);

  const int rows = binary.rows, cols = binary.cols, R = band_px;
  const int stride = (cols + 15) / 16 * 16;
  // Per column, the distance to the nearest non-zero (g_nz) and zero (g_z) pixel, capped at R + 1:
  // here the downward sweep (the nearest above or on the row), the upward one below.
  std::vector<uint8_t> g_nz(static_cast<size_t>(rows) * stride), g_z(g_nz.size());
  std::vector<uint8_t> row_in(stride, 0);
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
  const int cols8 = (cols + 7) / 8 * 8;
  const int16_t far_sq = static_cast<int16_t>((R + 1) * (R + 1));
  std::vector<int16_t> sq_nz(R + cols8 + R + 8, far_sq), sq_z(sq_nz.size(), far_sq);
  std::vector<float> row_out(cols8);
  const __m128i limit = _mm_set1_epi16(static_cast<int16_t>(R * R + 1));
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
    for (int x = 0; x < cols8; x += 8) {
      // The lanes of non-zero pixels, which look for the nearest zero one (g_z); the others look
      // for the nearest non-zero one (g_nz). Chunks of one kind need one window.
      const __m128i kind_nz = _mm_xor_si128(
          _mm_cmpeq_epi16(_mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&row_in[x])),
                                            zero8),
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
        d2 = window(sq_z.data());
      } else if (m == 0) {
        d2 = window(sq_nz.data());
      } else {
        const __m128i a = window(sq_z.data()), b = window(sq_nz.data());
        d2 = _mm_or_si128(_mm_and_si128(kind_nz, a), _mm_andnot_si128(kind_nz, b));
      }
      d2 = _mm_min_epi16(d2, limit);
      _mm_storeu_ps(&row_out[x], _mm_sqrt_ps(_mm_cvtepi32_ps(_mm_unpacklo_epi16(d2, zero8))));
      _mm_storeu_ps(&row_out[x + 4], _mm_sqrt_ps(_mm_cvtepi32_ps(_mm_unpackhi_epi16(d2, zero8))));
    }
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
