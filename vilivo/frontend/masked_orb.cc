// Masked ORB; rBRIEF's pattern rotation and comparisons, its SIMD kernel, once for every SIMD
// target (Highway's foreach_target): the same float products and sums and the same rounding on
// each, so the same descriptors as cv::ORB's.
#include "vilivo/frontend/masked_orb.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vilivo/frontend/masked_orb.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "vilivo/core/error.h"

#ifndef VILIVO_FRONTEND_MASKED_ORB_ONCE
#define VILIVO_FRONTEND_MASKED_ORB_ONCE
namespace vilivo::orb {
constexpr int kPatternPoints = 512;
constexpr int kDescriptorBytes = kPatternPoints / 16;
}  // namespace vilivo::orb
#endif

HWY_BEFORE_NAMESPACE();
namespace vilivo::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// rBRIEF as cv::ORB computes it: each pattern point rotated by the keypoint's angle in float
// (x a - y b, x b + y a, no FMA), rounded to the nearest pixel (ties to even, as cvRound),
// 256 comparisons of pairs, one bit each. A vector of points at a time, then a vector of pairs.
void DescribeOrb(const float* pattern_x, const float* pattern_y, const uint8_t* center, int step, float a, float b,
                 uint8_t* desc) {
  constexpr int kPoints = orb::kPatternPoints;
  HWY_ALIGN int32_t offset[kPoints];
  HWY_ALIGN uint8_t value[kPoints];
#if HWY_TARGET == HWY_SCALAR
  // Highway's scalar NearestInt adds 1/2 in float, which rounds 0.49999997 up: lrint rounds as
  // the vector conversions do.
  for (int i = 0; i < kPoints; ++i) {
    const float x = pattern_x[i] * a - pattern_y[i] * b, y = pattern_x[i] * b + pattern_y[i] * a;
    offset[i] = static_cast<int32_t>(std::lrint(y)) * step + static_cast<int32_t>(std::lrint(x));
  }
#else
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const auto va = hn::Set(d, a), vb = hn::Set(d, b);
  const auto vstep = hn::Set(di, step);
  for (int i = 0; i < kPoints; i += lanes) {  // 512 is a multiple of every vector's lanes
    const auto px = hn::LoadU(d, pattern_x + i), py = hn::LoadU(d, pattern_y + i);
    const auto ix = hn::NearestInt(hn::Sub(hn::Mul(px, va), hn::Mul(py, vb)));
    const auto iy = hn::NearestInt(hn::Add(hn::Mul(px, vb), hn::Mul(py, va)));
    hn::Store(hn::Add(hn::Mul(iy, vstep), ix), di, offset + i);
  }
#endif
  for (int k = 0; k < kPoints; ++k) value[k] = center[offset[k]];
  const hn::ScalableTag<uint8_t> d8;
  const int pairs = static_cast<int>(hn::Lanes(d8));
  if (pairs >= 8) {  // a vector of pairs gives pairs / 8 whole descriptor bytes
    for (int i = 0; i < kPoints; i += 2 * pairs) {
      hn::Vec<decltype(d8)> first, second;
      hn::LoadInterleaved2(d8, value + i, first, second);
      hn::StoreMaskBits(d8, hn::Lt(first, second), desc + i / 16);
    }
  } else {
    for (int byte = 0; byte < orb::kDescriptorBytes; ++byte) {
      uint8_t bits = 0;
      for (int k = 0; k < 8; ++k) bits |= static_cast<uint8_t>(value[16 * byte + 2 * k] < value[16 * byte + 2 * k + 1]) << k;
      desc[byte] = bits;
    }
  }
}

}  // namespace vilivo::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vilivo {

HWY_EXPORT(DescribeOrb);
namespace {

constexpr float kHarrisK = 0.04f;
constexpr int kHarrisBlock = 7;
using orb::kDescriptorBytes;

// The smallest rectangle that holds every non-zero pixel of `mask` inside `inner`; empty if none.
cv::Rect nonZeroBox(const cv::Mat& mask, const cv::Rect& inner) {
  int top = -1, bottom = -1;
  std::vector<uint8_t> columns(inner.width, 0);
  for (int r = inner.y; r < inner.y + inner.height; ++r) {
    const uint8_t* m = mask.ptr<uint8_t>(r) + inner.x;
    uint8_t any = 0;
    for (int c = 0; c < inner.width; ++c) {
      columns[c] |= m[c];
      any |= m[c];
    }
    if (any) {
      if (top < 0) top = r;
      bottom = r;
    }
  }
  if (top < 0) return {};
  int left = 0, right = inner.width - 1;
  while (!columns[left]) ++left;
  while (!columns[right]) --right;
  return {inner.x + left, top, right - left + 1, bottom - top + 1};
}

// cv::ORB's Harris measure on a 7x7 block of Sobel-like gradients, in its integer sums and float
// arithmetic.
void harrisResponses(const cv::Mat& level, std::vector<cv::KeyPoint>& keypoints, size_t begin,
                     size_t end) {
  const int step = static_cast<int>(level.step);
  const int r = kHarrisBlock / 2;
  const float scale = 1.f / ((1 << 2) * kHarrisBlock * 255.f);
  const float scale_sq_sq = scale * scale * scale * scale;
  for (size_t i = begin; i < end; ++i) {
    const int x0 = cvRound(keypoints[i].pt.x), y0 = cvRound(keypoints[i].pt.y);
    const uint8_t* block = level.ptr<uint8_t>(y0 - r) + (x0 - r);
    int a = 0, b = 0, c = 0;
    for (int y = 0; y < kHarrisBlock; ++y) {
      for (int x = 0; x < kHarrisBlock; ++x) {
        const uint8_t* p = block + y * step + x;
        const int ix = (p[1] - p[-1]) * 2 + (p[-step + 1] - p[-step - 1]) + (p[step + 1] - p[step - 1]);
        const int iy = (p[step] - p[-step]) * 2 + (p[step - 1] - p[-step - 1]) + (p[step + 1] - p[-step + 1]);
        a += ix * ix;
        b += iy * iy;
        c += ix * iy;
      }
    }
    keypoints[i].response =
        ((float)a * b - (float)c * c - kHarrisK * ((float)a + b) * ((float)a + b)) * scale_sq_sq;
  }
}

// The intensity centroid's direction over the circular patch, in degrees (cv::fastAtan2).
float centroidAngle(const cv::Mat& level, const cv::Point& at, const std::vector<int>& umax, int half) {
  const int step = static_cast<int>(level.step);
  const uint8_t* center = level.ptr<uint8_t>(at.y) + at.x;
  int m_01 = 0, m_10 = 0;
  for (int u = -half; u <= half; ++u) m_10 += u * center[u];
  for (int v = 1; v <= half; ++v) {
    int v_sum = 0;
    const int d = umax[v];
    for (int u = -d; u <= d; ++u) {
      const int plus = center[u + v * step], minus = center[u - v * step];
      v_sum += plus - minus;
      m_10 += u * (plus + minus);
    }
    m_01 += v * v_sum;
  }
  return cv::fastAtan2((float)m_01, (float)m_10);
}

}  // namespace

MaskedOrb::MaskedOrb(const OrbParams& params, cv::Size image_size) : params_(params) {
  VILIVO_CHECK_MSG(params.max_features >= 0 && params.scale_factor > 1.0f && params.levels >= 1 &&
                       params.edge_threshold >= 0 && params.patch_size >= 2 &&
                       params.fast_threshold >= 0,
                   "ORB parameters: max_features >= 0, scale_factor > 1, levels >= 1, "
                   "edge_threshold >= 0, patch_size >= 2, fast_threshold >= 0");
  if (params.patch_size == 31) {
    fallback_ = cv::ORB::create(params.max_features, params.scale_factor, params.levels,
                                params.edge_threshold, 0, 2, cv::ORB::HARRIS_SCORE,
                                params.patch_size, params.fast_threshold);
    return;
  }
  const int half = params.patch_size / 2;
  const int harris_block_size = 9;  // cv::ORB's border allowance for the Harris block
  const int desc_patch = cvCeil(half * std::sqrt(2.0));
  border_ = std::max(params.edge_threshold, std::max(desc_patch, harris_block_size / 2)) + 1;

  umax_.assign(half + 2, 0);
  const int vmax = cvFloor(half * std::sqrt(2.f) / 2 + 1);
  const int vmin = cvCeil(half * std::sqrt(2.f) / 2);
  for (int v = 0; v <= vmax; ++v) umax_[v] = cvRound(std::sqrt((double)half * half - v * v));
  for (int v = half, v0 = 0; v >= vmin; --v) {  // make the circle symmetric
    while (umax_[v0] == umax_[v0 + 1]) ++v0;
    umax_[v] = v0;
    ++v0;
  }

  cv::RNG rng(0x34985739);
  pattern_x_.resize(512);
  pattern_y_.resize(512);
  pattern_reach_ = 0;
  for (size_t i = 0; i < pattern_x_.size(); ++i) {
    const int x = rng.uniform(-params.patch_size / 2, params.patch_size / 2 + 1);
    const int y = rng.uniform(-params.patch_size / 2, params.patch_size / 2 + 1);
    pattern_x_[i] = static_cast<float>(x);
    pattern_y_[i] = static_cast<float>(y);
    pattern_reach_ = std::max(pattern_reach_, cvCeil(std::sqrt(double(x) * x + double(y) * y)) + 1);
  }
  plan_ = makePlan(image_size);
}

MaskedOrb::Plan MaskedOrb::makePlan(cv::Size image_size) const {
  Plan plan;
  plan.image_size = image_size;
  const int levels = params_.levels;
  const double scale_factor = params_.scale_factor;
  for (int l = 0; l < levels; ++l) {
    const float scale = static_cast<float>(std::pow(scale_factor, static_cast<double>(l)));
    const float inv_scale = 1.0f / scale;
    plan.level_scale.push_back(scale);
    plan.level_size.emplace_back(cvRound(image_size.width * inv_scale),
                                 cvRound(image_size.height * inv_scale));
    VILIVO_CHECK_MSG(plan.level_size.back().area() > 0,
                     "ORB: a " << image_size.width << "x" << image_size.height << " image has no "
                               << "pyramid level " << l << " at scale factor " << scale_factor);
    if (l > 0) plan.resizers.emplace_back(plan.level_size[l - 1], plan.level_size[l]);
  }
  // cv::ORB's share of the features per level: geometric in the scale, the rest to the last.
  const float factor = static_cast<float>(1.0 / scale_factor);
  float desired = params_.max_features * (1 - factor) /
                  (1 - static_cast<float>(std::pow(static_cast<double>(factor), static_cast<double>(levels))));
  int sum = 0;
  plan.features_per_level.assign(levels, 0);
  for (int l = 0; l < levels - 1; ++l) {
    plan.features_per_level[l] = cvRound(desired);
    sum += plan.features_per_level[l];
    desired *= factor;
  }
  plan.features_per_level[levels - 1] = std::max(params_.max_features - sum, 0);
  return plan;
}

void MaskedOrb::detectAndCompute(const cv::Mat& grey, const cv::Mat& mask,
                                 std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors) const {
  VILIVO_CHECK_MSG(grey.type() == CV_8UC1, "ORB: the image must be CV_8UC1");
  VILIVO_CHECK_MSG(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == grey.size()),
                   "ORB: the mask must be empty or CV_8UC1 of the image's size");
  keypoints.clear();
  if (grey.empty()) {
    descriptors.release();
    return;
  }
  if (fallback_) {
    fallback_->detectAndCompute(grey, mask, keypoints, descriptors);
    return;
  }
  if (grey.size() == plan_.image_size) detect(plan_, grey, mask, keypoints, descriptors);
  else detect(makePlan(grey.size()), grey, mask, keypoints, descriptors);
}

void MaskedOrb::detect(const Plan& plan, const cv::Mat& grey, const cv::Mat& mask,
                       std::vector<cv::KeyPoint>& out, cv::Mat& descriptors) const {
  const int levels = params_.levels;
  const int b = border_;
  const int edge = params_.edge_threshold;
  // Levels inside their own borders (reflected, as cv::ORB pads them), masks without borders.
  std::vector<cv::Mat> padded(levels), level(levels), level_mask(levels);
  for (int l = 0; l < levels; ++l) {
    const cv::Size size = plan.level_size[l];
    if (l == 0) {
      cv::copyMakeBorder(grey, padded[0], b, b, b, b, cv::BORDER_REFLECT_101);
      level[0] = padded[0](cv::Rect(b, b, size.width, size.height));
      level_mask[0] = mask;
      continue;
    }
    padded[l].create(size.height + 2 * b, size.width + 2 * b, CV_8UC1);
    level[l] = padded[l](cv::Rect(b, b, size.width, size.height));
    plan.resizers[l - 1].resize(level[l - 1], level[l]);
    cv::copyMakeBorder(level[l], padded[l], b, b, b, b, cv::BORDER_REFLECT_101 + cv::BORDER_ISOLATED);
    if (!mask.empty()) {
      level_mask[l].create(size, CV_8UC1);
      plan.resizers[l - 1].resize(level_mask[l - 1], level_mask[l]);
      cv::threshold(level_mask[l], level_mask[l], 254, 0, cv::THRESH_TOZERO);
    }
  }

  // FAST corners per level at least `edge` from the border and inside the mask, the best twice
  // the level's share of them by FAST score.
  std::vector<cv::KeyPoint> all, candidates, corners;
  std::vector<int> counts(levels, 0);
  for (int l = 0; l < levels; ++l) {
    const cv::Size size = plan.level_size[l];
    candidates.clear();
    if (size.width > 2 * edge && size.height > 2 * edge) {
      cv::Rect inner(edge, edge, size.width - 2 * edge, size.height - 2 * edge);
      if (!level_mask[l].empty()) inner = nonZeroBox(level_mask[l], inner);
      if (!inner.empty()) {
        // cv::FAST scores rows and columns 3 px inside its image and compares each corner with
        // its 8 neighbours: a window 4 px larger finds the corners of `inner` as on the level.
        const cv::Rect window = cv::Rect(inner.x - 4, inner.y - 4, inner.width + 8, inner.height + 8) &
                                cv::Rect(0, 0, size.width, size.height);
        cv::FAST(level[l](window), corners, params_.fast_threshold, true);
        for (cv::KeyPoint& k : corners) {
          const int x = cvRound(k.pt.x) + window.x, y = cvRound(k.pt.y) + window.y;
          if (!inner.contains(cv::Point(x, y))) continue;
          if (!level_mask[l].empty() && level_mask[l].at<uint8_t>(y, x) == 0) continue;
          k.pt = cv::Point2f(static_cast<float>(x), static_cast<float>(y));
          candidates.push_back(k);
        }
      }
    }
    cv::KeyPointsFilter::retainBest(candidates, 2 * plan.features_per_level[l]);
    for (cv::KeyPoint& k : candidates) {
      k.octave = l;
      k.size = params_.patch_size * plan.level_scale[l];
    }
    counts[l] = static_cast<int>(candidates.size());
    all.insert(all.end(), candidates.begin(), candidates.end());
  }
  if (all.empty()) {
    descriptors.release();
    return;
  }

  // The level's share by Harris response, then the orientation.
  out.reserve(all.size());
  size_t offset = 0;
  for (int l = 0; l < levels; ++l) {
    harrisResponses(level[l], all, offset, offset + counts[l]);
    candidates.assign(all.begin() + offset, all.begin() + offset + counts[l]);
    offset += counts[l];
    cv::KeyPointsFilter::retainBest(candidates, plan.features_per_level[l]);
    out.insert(out.end(), candidates.begin(), candidates.end());
  }
  const int half = params_.patch_size / 2;
  for (cv::KeyPoint& k : out)
    k.angle = centroidAngle(level[k.octave], cv::Point(cvRound(k.pt.x), cvRound(k.pt.y)), umax_, half);
  for (cv::KeyPoint& k : out) k.pt *= plan.level_scale[k.octave];

  // rBRIEF on the blurred levels: blur the rows the rotated pattern reaches, where needed.
  std::vector<int> row_min(levels, INT32_MAX), row_max(levels, INT32_MIN);
  for (const cv::KeyPoint& k : out) {
    const int y = cvRound(k.pt.y * (1.f / plan.level_scale[k.octave]));
    row_min[k.octave] = std::min(row_min[k.octave], y);
    row_max[k.octave] = std::max(row_max[k.octave], y);
  }
  for (int l = 0; l < levels; ++l) {
    if (row_min[l] > row_max[l]) continue;
    const int top = std::max(0, row_min[l] - pattern_reach_);
    const int bottom = std::min(plan.level_size[l].height, row_max[l] + pattern_reach_ + 1);
    cv::Mat band = level[l](cv::Rect(0, top, plan.level_size[l].width, bottom - top));
    cv::GaussianBlur(band, band, cv::Size(7, 7), 2, 2, cv::BORDER_REFLECT_101);
  }
  descriptors.create(static_cast<int>(out.size()), kDescriptorBytes, CV_8U);
  for (size_t j = 0; j < out.size(); ++j) {
    const cv::KeyPoint& k = out[j];
    const cv::Mat& img = level[k.octave];
    const float scale = 1.f / plan.level_scale[k.octave];
    const float angle = k.angle * static_cast<float>(CV_PI / 180.f);
    const float a = static_cast<float>(std::cos(angle)), b = static_cast<float>(std::sin(angle));
    const uint8_t* center = img.ptr<uint8_t>(cvRound(k.pt.y * scale)) + cvRound(k.pt.x * scale);
    describe(center, static_cast<int>(img.step), a, b, descriptors.ptr<uint8_t>(static_cast<int>(j)));
  }
}

// rBRIEF as cv::ORB computes it (the kernel above).
void MaskedOrb::describe(const uint8_t* center, int step, float a, float b, uint8_t* desc) const {
  VILIVO_CHECK(pattern_x_.size() == orb::kPatternPoints && pattern_y_.size() == orb::kPatternPoints);
  HWY_DYNAMIC_DISPATCH(DescribeOrb)(pattern_x_.data(), pattern_y_.data(), center, step, a, b, desc);
}

}  // namespace vilivo
#endif  // HWY_ONCE
