#include "vilivo/frontend/noisy_segmenter.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "vilivo/core/simd.h"
#include "vilivo/frontend/surround_view.h"

namespace vilivo {
namespace {

// A fixed mask as the "base segmenter".
class FixedSegmenter final : public FreeSpaceSegmenter {
 public:
  explicit FixedSegmenter(cv::Mat m) : m_(std::move(m)) {}
  std::string name() const override { return "fixed"; }
  cv::Mat segment(const SegmentationInput&) const override { return m_.clone(); }

 private:
  cv::Mat m_;
};

// A parking-lot-like mask: free, a footprint, a wall band, two cars, a thin pole.
cv::Mat sceneMask() {
  cv::Mat m(384, 384, CV_8UC1, cv::Scalar(kMaskFree));
  m(cv::Rect(162, 132, 60, 120)).setTo(kMaskUnobserved);  // footprint
  m(cv::Rect(0, 0, 384, 40)).setTo(kMaskObstacle);       // wall
  m(cv::Rect(40, 150, 50, 110)).setTo(kMaskObstacle);    // car
  m(cv::Rect(290, 120, 50, 110)).setTo(kMaskObstacle);   // car
  m(cv::Rect(200, 300, 3, 40)).setTo(kMaskObstacle);     // pole / kerb, 3 px thick
  return m;
}

TEST(NoisySegmenterTest, NoNoiseIsTheIdentity) {
  const FixedSegmenter base(sceneMask());
  const NoisySegmenter noisy(base, SegmentationNoiseParams::none());
  SegmentationInput in;
  in.frame = 7;
  EXPECT_EQ(cv::countNonZero(noisy.segment(in) != sceneMask()), 0);
}

// The same seed and frame give the same mask; another seed or another frame another one. The
// footprint is untouched.
TEST(NoisySegmenterTest, SeededAndKeyedByFrame) {
  const FixedSegmenter base(sceneMask());
  SegmentationNoiseParams p;
  p.seed = 42;
  const NoisySegmenter a(base, p), b(base, p);
  p.seed = 43;
  const NoisySegmenter c(base, p);
  const cv::Mat m = sceneMask();
  const cv::Mat a5 = a.corrupt(m, 5);
  EXPECT_EQ(cv::countNonZero(a5 != b.corrupt(m, 5)), 0);
  EXPECT_GT(cv::countNonZero(a5 != c.corrupt(m, 5)), 100);
  EXPECT_GT(cv::countNonZero(a5 != a.corrupt(m, 6)), 0);
  EXPECT_EQ(cv::countNonZero((a5 == kMaskUnobserved) != (m == kMaskUnobserved)), 0);
}

// Every SIMD target corrupts a mask into the scalar one's bytes (the boundary's row kernel, the
// banded distance, the components).
TEST(NoisySegmenterTest, EverySimdTargetGivesTheScalarMask) {
  const FixedSegmenter base(sceneMask());
  SegmentationNoiseParams p;
  p.seed = 42;
  const NoisySegmenter noisy(base, p);
  const cv::Mat m = sceneMask();
  cv::Mat want[3];
  {
    const ScopedSimdTarget scalar(supportedSimdTargets().back());
    for (int f = 0; f < 3; ++f) want[f] = noisy.corrupt(m, 5 + 20 * f);
  }
  EXPECT_GT(cv::countNonZero(want[0] != m), 100);
  forEachSimdTarget([&](const SimdTarget& t) {
    for (int f = 0; f < 3; ++f) EXPECT_EQ(cv::countNonZero(noisy.corrupt(m, 5 + 20 * f) != want[f]), 0) << t.name;
  });
}

// Flicker is small from one frame to the next, the slow field drifts over the period: frames 10
// and 11 differ in fewer pixels than frames 10 and 60. Default noise keeps the IoU against the
// clean mask in the range of a decent network (measured 0.96-0.97 on this mask).
TEST(NoisySegmenterTest, FlickerAndDriftAndIoU) {
  const FixedSegmenter base(sceneMask());
  SegmentationNoiseParams p;
  p.seed = 1;
  p.false_blobs_per_frame = 0.0;
  const NoisySegmenter n(base, p);
  const cv::Mat m = sceneMask();
  const int d_next = cv::countNonZero(n.corrupt(m, 10) != n.corrupt(m, 11));
  const int d_far = cv::countNonZero(n.corrupt(m, 10) != n.corrupt(m, 60));
  EXPECT_GT(d_next, 0);
  EXPECT_LT(2 * d_next, d_far);
  const NoisySegmenter dflt(base, SegmentationNoiseParams{});
  for (uint64_t f = 0; f < 10; ++f) {
    const double iou = freeSpaceIoU(dflt.corrupt(m, f), m);
    EXPECT_GT(iou, 0.93) << f;
    EXPECT_LT(iou, 0.995) << f;
  }
}

// A pure bias moves a straight boundary by exactly that many pixels.
TEST(NoisySegmenterTest, BiasMovesTheBoundary) {
  SegmentationNoiseParams p = SegmentationNoiseParams::none();
  p.boundary_bias_px = 3.0;
  cv::Mat m(384, 384, CV_8UC1, cv::Scalar(kMaskFree));
  m(cv::Rect(0, 0, 384, 100)).setTo(kMaskObstacle);
  const FixedSegmenter base(m);
  const cv::Mat out = NoisySegmenter(base, p).corrupt(m, 0);
  for (int u = 0; u < 384; u += 17) {
    EXPECT_EQ(out.at<uint8_t>(102, u), kMaskObstacle);
    EXPECT_EQ(out.at<uint8_t>(103, u), kMaskFree);
  }
  p.boundary_bias_px = -2.0;
  const cv::Mat shrunk = NoisySegmenter(base, p).corrupt(m, 0);
  EXPECT_EQ(shrunk.at<uint8_t>(97, 50), kMaskObstacle);
  EXPECT_EQ(shrunk.at<uint8_t>(98, 50), kMaskFree);
}

// Thin obstacles are missed with the given probability, thick ones never.
TEST(NoisySegmenterTest, MissesThinObstacles) {
  SegmentationNoiseParams p = SegmentationNoiseParams::none();
  p.miss_probability = 1.0;
  const cv::Mat m = sceneMask();
  const FixedSegmenter base(m);
  const cv::Mat out = NoisySegmenter(base, p).corrupt(m, 3);
  EXPECT_EQ(cv::countNonZero(out(cv::Rect(200, 300, 3, 40)) == kMaskObstacle), 0);
  EXPECT_EQ(cv::countNonZero(out(cv::Rect(40, 150, 50, 110)) == kMaskObstacle), 50 * 110);
  // With probability 0.5 some frames miss it and some do not.
  p.miss_probability = 0.5;
  const NoisySegmenter half(base, p);
  int missed = 0;
  for (uint64_t f = 0; f < 40; ++f) missed += half.corrupt(m, f).at<uint8_t>(320, 201) == kMaskFree;
  EXPECT_GT(missed, 8);
  EXPECT_LT(missed, 32);
}

// False blobs land in free space only, a Poisson number a frame.
TEST(NoisySegmenterTest, FalseBlobsInFreeSpace) {
  SegmentationNoiseParams p = SegmentationNoiseParams::none();
  p.false_blobs_per_frame = 3.0;
  const cv::Mat m = sceneMask();
  const FixedSegmenter base(m);
  const NoisySegmenter n(base, p);
  int frames_with_blobs = 0;
  for (uint64_t f = 0; f < 20; ++f) {
    const cv::Mat out = n.corrupt(m, f);
    // Nothing that was an obstacle became free, the footprint is kept.
    EXPECT_EQ(cv::countNonZero((m == kMaskObstacle) & (out != kMaskObstacle)), 0);
    EXPECT_EQ(cv::countNonZero((m == kMaskUnobserved) != (out == kMaskUnobserved)), 0);
    frames_with_blobs += cv::countNonZero((m == kMaskFree) & (out == kMaskObstacle)) > 0;
  }
  EXPECT_GE(frames_with_blobs, 15);  // P(no blob in a frame) = exp(-3) = 5 %
}

// With a range exponent the boundary moves more far from the view's centre than near it: two
// circular boundaries, at 0.64 and 1.36 x the reference range.
TEST(NoisySegmenterTest, RangeExponentGrowsTheSpreadWithRange) {
  cv::Mat m(384, 384, CV_8UC1, cv::Scalar(kMaskObstacle));
  cv::circle(m, {192, 192}, 170, cv::Scalar(kMaskFree), cv::FILLED);
  cv::circle(m, {192, 192}, 80, cv::Scalar(kMaskObstacle), cv::FILLED);
  cv::circle(m, {192, 192}, 40, cv::Scalar(kMaskFree), cv::FILLED);
  const FixedSegmenter base(m);
  const auto farOverNear = [&](double exponent) {
    SegmentationNoiseParams p = SegmentationNoiseParams::none();
    p.seed = 4;
    p.boundary_sigma_px = 2.0;
    p.boundary_length_px = 12.0;
    p.boundary_range_exponent = exponent;
    p.boundary_reference_px = 125.0;
    const NoisySegmenter n(base, p);
    double near = 0, far = 0;
    for (uint64_t f = 0; f < 8; ++f) {
      const cv::Mat changed = n.corrupt(m, f * 100) != m;
      for (int v = 0; v < 384; ++v)
        for (int u = 0; u < 384; ++u) {
          if (!changed.at<uint8_t>(v, u)) continue;
          const double r = std::hypot(u - 191.5, v - 191.5);
          if (r > 60 && r < 100) near += 1.0 / 80;  // per unit of boundary length
          if (r > 150 && r < 190) far += 1.0 / 170;
        }
    }
    return far / near;
  };
  const double flat = farOverNear(0.0), ranged = farOverNear(2.0);
  EXPECT_GT(flat, 0.6);
  EXPECT_LT(flat, 1.6);
  EXPECT_GT(ranged, 3.0);  // (1.36 / 0.64)^2 = 4.5 in displacement
}

// The erosion limit keeps an object's core: a 12 px bar under a bias that shrinks obstacles by
// 10 px vanishes without it and keeps its middle with it.
TEST(NoisySegmenterTest, ErosionLimitKeepsAnObjectsCore) {
  cv::Mat m(384, 384, CV_8UC1, cv::Scalar(kMaskFree));
  m(cv::Rect(100, 50, 12, 200)).setTo(kMaskObstacle);
  const FixedSegmenter base(m);
  SegmentationNoiseParams p = SegmentationNoiseParams::none();
  p.boundary_bias_px = -10.0;
  EXPECT_EQ(cv::countNonZero(NoisySegmenter(base, p).corrupt(m, 0) == kMaskObstacle), 0);
  p.boundary_erosion_limit = 0.5;
  const cv::Mat kept = NoisySegmenter(base, p).corrupt(m, 0);
  const int left = cv::countNonZero(kept == kMaskObstacle);
  EXPECT_GT(left, 0);
  EXPECT_LT(left, 12 * 200);
  EXPECT_EQ(kept.at<uint8_t>(150, 105), kMaskObstacle);  // the middle columns
  EXPECT_EQ(kept.at<uint8_t>(150, 100), kMaskFree);      // the edge went
  // Nothing outside the bar changed.
  EXPECT_EQ(cv::countNonZero((kept == kMaskObstacle) & (m != kMaskObstacle)), 0);
}

// A static share of 1 freezes the slow field: frames far apart give the same mask; without it
// they differ.
TEST(NoisySegmenterTest, StaticShareNeverDrifts) {
  const cv::Mat m = sceneMask();
  const FixedSegmenter base(m);
  SegmentationNoiseParams p = SegmentationNoiseParams::none();
  p.seed = 9;
  p.boundary_sigma_px = 3.0;
  p.boundary_static_share = 1.0;
  const NoisySegmenter frozen(base, p);
  EXPECT_EQ(cv::countNonZero(frozen.corrupt(m, 3) != frozen.corrupt(m, 3000)), 0);
  EXPECT_GT(cv::countNonZero(frozen.corrupt(m, 3) != m), 0);
  p.boundary_static_share = 0.0;
  const NoisySegmenter drifting(base, p);
  EXPECT_GT(cv::countNonZero(drifting.corrupt(m, 3) != drifting.corrupt(m, 3000)), 0);
}

}  // namespace
}  // namespace vilivo
