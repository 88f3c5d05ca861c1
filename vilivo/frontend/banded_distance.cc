#include "vilivo/frontend/banded_distance.h"

// The two sweeps and the row windows once for every SIMD target (Highway's foreach_target): the
// same integer minima and the same IEEE square roots on each.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vilivo/frontend/banded_distance.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/aligned_allocator.h>
#include <hwy/highway.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "vilivo/core/error.h"

HWY_BEFORE_NAMESPACE();
namespace vilivo::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The separable transform of the header: the columns' capped distances in byte lanes, the rows'
// windows in 16-bit lanes (the squares of R + 1 and R fit them: R <= kMaxSimdBand), a vector of
// columns or pixels at a time. Writes rows x cols floats at out (out_step floats a row).
void BandedDistance(const uint8_t* binary, size_t binary_step, int rows, int cols, int R, float* out,
                    size_t out_step) {
  const hn::ScalableTag<uint8_t> d8;
  const hn::ScalableTag<int16_t> d16;
  const hn::Rebind<uint8_t, decltype(d16)> d8h;  // bytes widened to 16-bit lanes
  const hn::ScalableTag<int32_t> d32;
  const hn::Rebind<int16_t, decltype(d32)> d16h;  // 16-bit lanes widened to 32
  const hn::Rebind<float, decltype(d32)> df;
  const int n8 = static_cast<int>(hn::Lanes(d8)), n16 = static_cast<int>(hn::Lanes(d16)),
            n32 = static_cast<int>(hn::Lanes(d32));
  const int stride = (cols + n8 - 1) / n8 * n8;        // a row of the column distances
  const int padded = (cols + n16 - 1) / n16 * n16;     // a row of the windows
  // Per column, the distance to the nearest non-zero (g_nz) and zero (g_z) pixel, capped at R + 1:
  // here the downward sweep (the nearest above or on the row), the upward one below.
  hwy::AlignedFreeUniquePtr<uint8_t[]> g_nz = hwy::AllocateAligned<uint8_t>(static_cast<size_t>(rows) * stride);
  hwy::AlignedFreeUniquePtr<uint8_t[]> g_z = hwy::AllocateAligned<uint8_t>(static_cast<size_t>(rows) * stride);
  std::vector<uint8_t> row_in(std::max(stride, padded), 0);
  const auto cap = hn::Set(d8, static_cast<uint8_t>(R + 1)), one = hn::Set(d8, uint8_t{1});
  for (int v = 0; v < rows; ++v) {
    std::memcpy(row_in.data(), binary + v * binary_step, cols);
    uint8_t* nz = &g_nz[static_cast<size_t>(v) * stride];
    uint8_t* z = &g_z[static_cast<size_t>(v) * stride];
    for (int k = 0; k < stride; k += n8) {
      const auto is_zero = hn::Eq(hn::LoadU(d8, &row_in[k]), hn::Zero(d8));
      const auto up_nz = v ? hn::Min(hn::SaturatedAdd(hn::Load(d8, nz - stride + k), one), cap) : cap;
      const auto up_z = v ? hn::Min(hn::SaturatedAdd(hn::Load(d8, z - stride + k), one), cap) : cap;
      hn::Store(hn::IfThenElseZero(is_zero, up_nz), d8, nz + k);
      hn::Store(hn::IfThenZeroElse(is_zero, up_z), d8, z + k);
    }
  }

  // Bottom to top: the upward sweep finishes a row of the columns, then (while that row is in
  // the cache) the minimum of dx^2 + column^2 over the window, in padded rows of squares whose
  // pads (outside the image) are (R + 1)^2: never nearer than the band.
  const int16_t far_sq = static_cast<int16_t>((R + 1) * (R + 1));
  std::vector<int16_t> sq_nz(R + padded + R, far_sq), sq_z(sq_nz.size(), far_sq);
  HWY_ALIGN int16_t d2_lanes[hn::MaxLanes(d16)];
  const auto limit = hn::Set(d16, static_cast<int16_t>(R * R + 1));
  const auto window = [&](const int16_t* c) {
    auto acc = hn::LoadU(d16, c);
    for (int dx = 1; dx <= R; ++dx) {
      const auto dd = hn::Set(d16, static_cast<int16_t>(dx * dx));
      acc = hn::Min(acc, hn::Add(hn::LoadU(d16, c - dx), dd));
      acc = hn::Min(acc, hn::Add(hn::LoadU(d16, c + dx), dd));
    }
    return acc;
  };
  for (int v = rows - 1; v >= 0; --v) {
    uint8_t* nz = &g_nz[static_cast<size_t>(v) * stride];
    uint8_t* z = &g_z[static_cast<size_t>(v) * stride];
    if (v + 1 < rows)
      for (int k = 0; k < stride; k += n8) {
        hn::Store(hn::Min(hn::Load(d8, nz + k), hn::SaturatedAdd(hn::Load(d8, nz + stride + k), one)), d8, nz + k);
        hn::Store(hn::Min(hn::Load(d8, z + k), hn::SaturatedAdd(hn::Load(d8, z + stride + k), one)), d8, z + k);
      }
    // Only the first cols are squared in: the pads stay (R + 1)^2.
    int u = 0;
    for (; u + n16 <= cols; u += n16) {
      const auto a = hn::BitCast(d16, hn::PromoteTo(hn::RebindToUnsigned<decltype(d16)>(), hn::LoadU(d8h, nz + u)));
      const auto b = hn::BitCast(d16, hn::PromoteTo(hn::RebindToUnsigned<decltype(d16)>(), hn::LoadU(d8h, z + u)));
      hn::StoreU(hn::Mul(a, a), d16, &sq_nz[R + u]);
      hn::StoreU(hn::Mul(b, b), d16, &sq_z[R + u]);
    }
    for (; u < cols; ++u) {
      sq_nz[R + u] = static_cast<int16_t>(nz[u] * nz[u]);
      sq_z[R + u] = static_cast<int16_t>(z[u] * z[u]);
    }
    std::memcpy(row_in.data(), binary + v * binary_step, cols);
    std::fill(row_in.begin() + cols, row_in.end(), uint8_t{0});
    float* row_out = out + v * out_step;
    for (int x = 0; x < cols; x += n16) {
      // The non-zero pixels' distance is to the zero ones (sq_z), the zero pixels' to the others.
      const auto bytes = hn::PromoteTo(hn::RebindToUnsigned<decltype(d16)>(), hn::LoadU(d8h, &row_in[x]));
      const auto kind_nz = hn::RebindMask(d16, hn::Ne(bytes, hn::Zero(hn::RebindToUnsigned<decltype(d16)>())));
      hn::Vec<decltype(d16)> d2;
      if (hn::AllTrue(d16, kind_nz)) d2 = window(&sq_z[R + x]);
      else if (hn::AllFalse(d16, kind_nz)) d2 = window(&sq_nz[R + x]);
      else d2 = hn::IfThenElse(kind_nz, window(&sq_z[R + x]), window(&sq_nz[R + x]));
      hn::Store(hn::Min(d2, limit), d16, d2_lanes);
      for (int j = 0; j < n16 && x + j < cols; j += n32) {
        const auto root = hn::Sqrt(hn::ConvertTo(df, hn::PromoteTo(d32, hn::Load(d16h, d2_lanes + j))));
        if (x + j + n32 <= cols) {
          hn::StoreU(root, df, row_out + x + j);
        } else {
          HWY_ALIGN float tail[hn::MaxLanes(df)];
          hn::Store(root, df, tail);
          std::memcpy(row_out + x + j, tail, sizeof(float) * (cols - x - j));
        }
      }
    }
  }
}

}  // namespace vilivo::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vilivo {

HWY_EXPORT(BandedDistance);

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
  cv::Mat out(binary.rows, binary.cols, CV_32FC1);
  HWY_DYNAMIC_DISPATCH(BandedDistance)(binary.data, binary.step, binary.rows, binary.cols, band_px,
                                       out.ptr<float>(), out.step / sizeof(float));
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
#endif  // HWY_ONCE
