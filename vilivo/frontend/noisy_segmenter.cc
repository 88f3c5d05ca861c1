// The noisy segmenter; the boundary displacement's row, its SIMD kernel, once for every SIMD
// target (Highway's foreach_target), comparisons that are the same on each.
#include "vilivo/frontend/noisy_segmenter.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vilivo/frontend/noisy_segmenter.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "vilivo/core/bev_grid.h"
#include "vilivo/core/counter_rng.h"
#include "vilivo/core/error.h"
#include "vilivo/frontend/banded_distance.h"
#include "vilivo/frontend/run_components.h"

HWY_BEFORE_NAMESPACE();
namespace vilivo::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One row of a field: between nodes i and i + 1 (columns span[i] to span[i + 1]) the blend of
// their values, normalised. A vector of columns at a time in double, each column's operations
// those of one at a time, so the same bytes.
void AddBlendedRow(const double* blend, int g, const int* span, const double* w0, const double* w1,
                   const double* inv_norm, float* row) {
  const hn::ScalableTag<double> d;
  const hn::Rebind<float, decltype(d)> df;
  const int lanes = static_cast<int>(hn::Lanes(d));
  for (int i = 0; i + 1 < g; ++i) {
    const double lo = blend[i], hi = blend[i + 1];
    const auto vlo = hn::Set(d, lo), vhi = hn::Set(d, hi);
    int u = span[i];
    for (; u + lanes <= span[i + 1]; u += lanes) {
      const auto v = hn::Mul(hn::Add(hn::Mul(hn::LoadU(d, w0 + u), vlo), hn::Mul(hn::LoadU(d, w1 + u), vhi)),
                             hn::LoadU(d, inv_norm + u));
      hn::StoreU(hn::Add(hn::LoadU(df, row + u), hn::DemoteTo(df, v)), df, row + u);
    }
    for (; u < span[i + 1]; ++u) row[u] += static_cast<float>((w0[u] * lo + w1[u] * hi) * inv_norm[u]);
  }
}

// One row of the boundary displacement: a pixel is free where its signed distance to the
// boundary (positive in free space), distance - 1/2, exceeds the field. A vector of pixels at a
// time: the sign flipped on obstacles, the comparisons' masks narrowed to bytes.
void DisplaceRow(const uint8_t* obstacle, const float* dist, const float* field, int n, uint8_t* out) {
  static_assert(kMaskFree == 255 && kMaskObstacle == 0);
  const hn::ScalableTag<float> d;
  const hn::Rebind<int32_t, decltype(d)> di;
  const hn::Rebind<uint8_t, decltype(d)> du8;
  const hn::Rebind<int8_t, decltype(d)> di8;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const auto half = hn::Set(d, 0.5f);
  int u = 0;
  for (; u + lanes <= n; u += lanes) {
    const auto on_obstacle = hn::RebindMask(d, hn::Ne(hn::PromoteTo(di, hn::LoadU(du8, obstacle + u)), hn::Zero(di)));
    const auto sd = hn::Sub(hn::LoadU(d, dist + u), half);
    const auto free = hn::Gt(hn::IfThenElse(on_obstacle, hn::Neg(sd), sd), hn::LoadU(d, field + u));
    hn::StoreU(hn::BitCast(du8, hn::DemoteTo(di8, hn::BitCast(di, hn::VecFromMask(d, free)))), du8, out + u);
  }
  for (; u < n; ++u) {
    const float sd = obstacle[u] ? -(dist[u] - 0.5f) : dist[u] - 0.5f;
    out[u] = sd > field[u] ? kMaskFree : kMaskObstacle;
  }
}

}  // namespace vilivo::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vilivo {

HWY_EXPORT(AddBlendedRow);
HWY_EXPORT(DisplaceRow);

namespace {

enum Substream : uint64_t { kSlowField = 0, kFlickerField = 1, kBlobs = 2, kMisses = 3, kStaticField = 4 };

double smoothstep(double t) { return t * t * (3.0 - 2.0 * t); }

// Adds scale * F to `acc` (n x n, CV_32F), F a smooth random field of unit variance at every
// pixel: normal values on a grid of nodes `spacing` px apart, blended with smoothstep weights
// and renormalised by the weights' norm. The blend is separable: each row first blends the two
// node rows it lies between, then each pixel the two nodes of that blend it lies between.
void addSmoothField(cv::Mat& acc, double spacing, uint64_t seed, uint64_t key, uint64_t substream,
                    double scale) {
  const int n = acc.rows;
  const int g = static_cast<int>(std::floor((n - 1) / spacing)) + 2;
  std::vector<double> z(static_cast<size_t>(g) * g);
  for (size_t i = 0; i < z.size(); ++i)
    z[i] = CounterRng(seed, RandomStream::kSegmentationNoise, key, substream, i).normal();
  std::vector<int> i0(n);
  std::vector<double> w0(n), w1(n), inv_norm(n);
  for (int u = 0; u < n; ++u) {
    const double x = u / spacing;
    i0[u] = std::min(static_cast<int>(std::floor(x)), g - 2);
    w1[u] = smoothstep(x - i0[u]);
    w0[u] = 1.0 - w1[u];
    inv_norm[u] = 1.0 / std::sqrt(w0[u] * w0[u] + w1[u] * w1[u]);
  }
  // The columns between two nodes: [span[i], span[i + 1]) have i0 == i (i0 never decreases).
  std::vector<int> span(g, n);
  for (int u = n - 1; u >= 0; --u) span[i0[u]] = u;
  for (int i = g - 2; i >= 0; --i) span[i] = std::min(span[i], span[i + 1]);
  std::vector<double> blend(g);
  for (int v = 0; v < n; ++v) {
    const int j = i0[v];
    const double b1 = w1[v], b0 = w0[v], row_scale = scale * inv_norm[v];
    const double* z0 = &z[static_cast<size_t>(j) * g];
    const double* z1 = z0 + g;
    for (int i = 0; i < g; ++i) blend[i] = row_scale * (b0 * z0[i] + b1 * z1[i]);
    HWY_DYNAMIC_DISPATCH(AddBlendedRow)(blend.data(), g, span.data(), w0.data(), w1.data(), inv_norm.data(),
                                        acc.ptr<float>(v));
  }
}

// g(r) = (r / reference)^exponent over an n x n view, r from its centre (double: the field is
// scaled in double and rounded once).
cv::Mat rangeGain(int n, double exponent, double reference_px) {
  VILIVO_CHECK_MSG(reference_px > 0.0, "segmentation noise: the reference range must be > 0 px");
  cv::Mat g(n, n, CV_64F);
  const double c = 0.5 * (n - 1), half_p = 0.5 * exponent, inv_ref2 = 1.0 / (reference_px * reference_px);
  for (int v = 0; v < n; ++v) {
    double* row = g.ptr<double>(v);
    const double dv2 = (v - c) * (v - c);
    for (int u = 0; u < n; ++u) row[u] = std::pow(((u - c) * (u - c) + dv2) * inv_ref2, half_p);
  }
  return g;
}

int poisson(double mean, CounterRng* rng) {
  if (mean <= 0.0) return 0;
  const double u = rng->uniform();
  double p = std::exp(-mean), cdf = p;
  int k = 0;
  while (u > cdf && k < 1000) {
    ++k;
    p *= mean / k;
    cdf += p;
  }
  return k;
}

}  // namespace

NoisySegmenter::NoisySegmenter(const FreeSpaceSegmenter& base, const SegmentationNoiseParams& params)
    : base_(base), params_(params) {
  if (params_.boundary_range_exponent != 0.0)
    gain_ = rangeGain(BevGrid::kPaperSize, params_.boundary_range_exponent, params_.boundary_reference_px);
}

SegmentationNoiseParams SegmentationNoiseParams::none() {
  SegmentationNoiseParams p;
  p.boundary_bias_px = 0.0;
  p.boundary_sigma_px = 0.0;
  p.flicker_sigma_px = 0.0;
  p.false_blobs_per_frame = 0.0;
  p.miss_probability = 0.0;
  return p;
}

cv::Mat NoisySegmenter::corrupt(const cv::Mat& mask, uint64_t frame) const {
  VILIVO_CHECK(mask.type() == CV_8UC1 && mask.rows == mask.cols);
  const SegmentationNoiseParams& P = params_;
  const int n = mask.rows;
  cv::Mat obstacle = mask == kMaskObstacle;  // 255 where obstacle

  // The displacement field d first: how far it reaches bounds the distances needed below.
  const bool displace = P.boundary_bias_px != 0.0 || P.boundary_sigma_px > 0.0 ||
                        P.flicker_sigma_px > 0.0;
  cv::Mat d_field;
  double d_min = 0.0, d_max = 0.0;
  if (displace) {
    // The random part first (zero mean), then g(r) and the bias.
    const bool ranged = P.boundary_range_exponent != 0.0;
    d_field = cv::Mat(n, n, CV_32F, cv::Scalar(ranged ? 0.0 : P.boundary_bias_px));
    if (P.boundary_sigma_px > 0.0) {
      const double share = std::clamp(P.boundary_static_share, 0.0, 1.0);
      const double drifting = std::sqrt(1.0 - share) * P.boundary_sigma_px;
      const int period = std::max(1, P.boundary_period_frames);
      const uint64_t epoch = frame / period;
      const double a = smoothstep(static_cast<double>(frame % period) / period);
      const double norm = std::sqrt((1 - a) * (1 - a) + a * a);
      if (drifting > 0.0) {
        addSmoothField(d_field, P.boundary_length_px, P.seed, epoch, kSlowField, (1 - a) / norm * drifting);
        addSmoothField(d_field, P.boundary_length_px, P.seed, epoch + 1, kSlowField, a / norm * drifting);
      }
      if (share > 0.0)
        addSmoothField(d_field, P.boundary_length_px, P.seed, 0, kStaticField, std::sqrt(share) * P.boundary_sigma_px);
    }
    if (P.flicker_sigma_px > 0.0)
      addSmoothField(d_field, P.flicker_length_px, P.seed, frame, kFlickerField, P.flicker_sigma_px);
    if (ranged) {
      const cv::Mat gain =
          gain_.rows == n ? gain_ : rangeGain(n, P.boundary_range_exponent, P.boundary_reference_px);
      for (int v = 0; v < n; ++v) {
        float* row = d_field.ptr<float>(v);
        const double* g = gain.ptr<double>(v);
        for (int u = 0; u < n; ++u) row[u] = static_cast<float>(P.boundary_bias_px + g[u] * row[u]);
      }
    }
    cv::minMaxLoc(d_field, &d_min, &d_max);
  }
  // Every decision below compares a distance to the other kind with a threshold of at most
  // `reach` px: a free pixel stays free when its distance - 1/2 exceeds d, an obstacle pixel
  // turns free when its distance is below 1/2 - d, a component is thin when no pixel of it lies
  // deeper than (thin_obstacle_px + 1) / 2. So distances are needed exactly only up to a band
  // just beyond that reach; anything farther decides the same way.
  double reach = 0.0;
  if (P.miss_probability > 0.0) reach = (P.thin_obstacle_px + 1.0) / 2.0;
  if (displace) reach = std::max({reach, d_max + 0.5, 0.5 - d_min});
  VILIVO_CHECK_MSG(std::isfinite(reach) && reach < 1e6,
                   "segmentation noise: the boundary field reaches " << reach << " px");
  const int band = static_cast<int>(std::ceil(reach)) + 1;
  cv::Mat dist;  // distanceToOtherKind(obstacle, band), once computed
  bool dist_current = false;  // ... and still that of `obstacle`

  // 1. Missed thin obstacles.
  if (P.miss_probability > 0.0) {
    dist = distanceToOtherKind(obstacle, band);
    const RunComponents components(obstacle, 255);
    const int count = components.count();
    std::vector<float> max_dist(count, 0.0f);
    std::vector<cv::Rect> box(count);  // each component's bounding box
    std::vector<uint8_t> boxed(count, 0);
    for (const RunComponents::Run& run : components.runs()) {
      const int c = run.component;
      const cv::Rect r(run.begin, run.row, run.end - run.begin, 1);
      box[c] = boxed[c] ? box[c] | r : r;
      boxed[c] = 1;
      const float* d = dist.ptr<float>(run.row);
      float m = max_dist[c];
      for (int u = run.begin; u < run.end; ++u) m = std::max(m, d[u]);
      max_dist[c] = m;
    }
    std::vector<uint8_t> missed(count, 0);
    bool any = false;
    for (int c = 0; c < count; ++c) {
      // A one-pixel line has max distance 1: thickness = 2 * max_dist - 1.
      if (2.0 * max_dist[c] - 1.0 > P.thin_obstacle_px) continue;
      CounterRng rng(P.seed, RandomStream::kSegmentationNoise, frame, kMisses,
                     static_cast<uint64_t>(components.firstPixel(c)));
      if (rng.uniform() < P.miss_probability) missed[c] = any = 1;
    }
    if (any) {
      components.fill(missed, 0, &obstacle);
      // The distances change only near the missed components (and only step 2 needs them).
      if (displace)
        for (int c = 0; c < count; ++c)
          if (missed[c]) refreshDistanceToOtherKind(obstacle, band, box[c], &dist);
    }
    dist_current = !any || displace;
  }

  // 2. Boundary displacement on the signed distance.
  cv::Mat out(n, n, CV_8UC1);
  if (displace) {
    if (!dist_current) dist = distanceToOtherKind(obstacle, band);
    // The erosion limit: an obstacle's pixels deeper than the limit x its largest depth never turn
    // free (a network thins an object, it does not wipe it out; step 1 does that). Objects whose
    // depth reaches the band are deeper than any erosion anyway.
    if (P.boundary_erosion_limit < 1.0) {
      const RunComponents components(obstacle, 255);
      std::vector<float> max_dist(components.count(), 0.0f);
      for (const RunComponents::Run& run : components.runs()) {
        const float* d = dist.ptr<float>(run.row);
        for (int u = run.begin; u < run.end; ++u) max_dist[run.component] = std::max(max_dist[run.component], d[u]);
      }
      const float limit = static_cast<float>(std::max(0.0, P.boundary_erosion_limit));
      for (const RunComponents::Run& run : components.runs()) {
        const float m = max_dist[run.component];
        if (m >= band) continue;
        float* d = dist.ptr<float>(run.row);
        for (int u = run.begin; u < run.end; ++u)
          if (d[u] > limit * m) d[u] = 1e9f;
      }
    }
    for (int v = 0; v < n; ++v)
      HWY_DYNAMIC_DISPATCH(DisplaceRow)(obstacle.ptr<uint8_t>(v), dist.ptr<float>(v), d_field.ptr<float>(v), n,
                  out.ptr<uint8_t>(v));
  } else {
    for (int v = 0; v < n; ++v) {
      const uint8_t* o = obstacle.ptr<uint8_t>(v);
      uint8_t* dst = out.ptr<uint8_t>(v);
      for (int u = 0; u < n; ++u) dst[u] = o[u] ? kMaskObstacle : kMaskFree;
    }
  }

  // 3. False obstacle blobs, centred in free space.
  CounterRng blob_rng(P.seed, RandomStream::kSegmentationNoise, frame, kBlobs, 0);
  const int blobs = poisson(P.false_blobs_per_frame, &blob_rng);
  for (int b = 0; b < blobs; ++b) {
    CounterRng r(P.seed, RandomStream::kSegmentationNoise, frame, kBlobs,
                 static_cast<uint64_t>(b) + 1);
    int u = std::min(n - 1, static_cast<int>(r.uniform() * n));
    int v = std::min(n - 1, static_cast<int>(r.uniform() * n));
    if (P.blob_range_exponent > 0.0) {
      // The centre in polar form with an area density proportional to r^exponent (the range's
      // CDF (r / r_corner)^(exponent + 2)), drawn again while it falls outside the view (at
      // most 64 times, then clamped to it).
      const double c = 0.5 * (n - 1), corner = std::sqrt(2.0) * c;
      for (int tries = 0; tries < 64; ++tries) {
        const double range = corner * std::pow(r.uniform(), 1.0 / (P.blob_range_exponent + 2.0));
        const double angle = 2.0 * M_PI * r.uniform();
        u = static_cast<int>(std::lround(c + range * std::cos(angle)));
        v = static_cast<int>(std::lround(c + range * std::sin(angle)));
        if (u >= 0 && v >= 0 && u < n && v < n) break;
      }
      u = std::clamp(u, 0, n - 1);
      v = std::clamp(v, 0, n - 1);
    }
    const double span = P.blob_radius_max_px - P.blob_radius_min_px;
    const double ra = P.blob_radius_min_px + span * r.uniform();
    const double rb = P.blob_radius_min_px + span * r.uniform();
    const double angle = 180.0 * r.uniform();
    if (mask.at<uint8_t>(v, u) != kMaskFree || out.at<uint8_t>(v, u) != kMaskFree) continue;
    cv::ellipse(out, cv::Point(u, v), cv::Size(static_cast<int>(std::lround(ra)),
                                               static_cast<int>(std::lround(rb))),
                angle, 0.0, 360.0, cv::Scalar(kMaskObstacle), cv::FILLED, cv::LINE_8);
  }

  // The footprint and unseen ground stay as they were.
  out.setTo(cv::Scalar(kMaskUnobserved), mask == kMaskUnobserved);
  return out;
}

}  // namespace vilivo
#endif  // HWY_ONCE
