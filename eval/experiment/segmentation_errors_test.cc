#include "eval/experiment/segmentation_errors.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "vilivo/frontend/free_space_segmenter.h"

namespace vilivo::eval {
namespace {

// Free ground, a footprint, a wall, a car, a 3 px pole.
cv::Mat labels() {
  cv::Mat m(384, 384, CV_8UC1, cv::Scalar(kMaskFree));
  m(cv::Rect(162, 132, 60, 120)).setTo(kMaskUnobserved);
  m(cv::Rect(0, 0, 384, 40)).setTo(kMaskObstacle);
  m(cv::Rect(40, 150, 50, 110)).setTo(kMaskObstacle);
  m(cv::Rect(250, 300, 3, 40)).setTo(kMaskObstacle);
  return m;
}

// The obstacles grown (k > 0) or shrunk (k < 0) by |k| px, the footprint kept.
cv::Mat moved(const cv::Mat& m, int k) {
  cv::Mat obstacle = m == kMaskObstacle, out;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * std::abs(k) + 1, 2 * std::abs(k) + 1});
  if (k > 0) cv::dilate(obstacle, out, kernel);
  else cv::erode(obstacle, out, kernel);
  cv::Mat r(m.size(), CV_8UC1, cv::Scalar(kMaskFree));
  r.setTo(kMaskObstacle, out);
  r.setTo(kMaskUnobserved, m == kMaskUnobserved);
  return r;
}

TEST(SegmentationErrors, APerfectSegmenterHasNone) {
  SegmentationErrorMeter meter;
  for (uint64_t f = 0; f < 3; ++f) meter.add(f, labels(), labels());
  const SegmentationErrors e = meter.result();
  EXPECT_EQ(e.frames, 3u);
  EXPECT_GT(e.boundary_pixels, 3u * 500);
  EXPECT_EQ(e.displacement_mean_px, 0.0);
  EXPECT_EQ(e.displacement_std_px, 0.0);
  EXPECT_EQ(e.gross_fraction, 0.0);
  EXPECT_EQ(e.false_obstacles_per_frame, 0.0);
  EXPECT_EQ(e.missed_area_fraction, 0.0);
  for (size_t m : e.objects_missed) EXPECT_EQ(m, 0u);
  EXPECT_DOUBLE_EQ(e.iou_mean, 1.0);
}

// Growing the obstacles by k px reads as a displacement of k, shrinking as -k; the 3 px pole
// is missed when shrunk by 2.
TEST(SegmentationErrors, GrowingAndShrinkingReadAsTheirSign) {
  for (int k : {2, 4, -2}) {
    SCOPED_TRACE(k);
    SegmentationErrorMeter meter;
    meter.add(0, labels(), moved(labels(), k));
    const SegmentationErrors e = meter.result();
    EXPECT_NEAR(e.displacement_mean_px, k, 0.35);
    EXPECT_NEAR(e.displacement_quantiles_px[2], k, 0.5);
    EXPECT_LT(e.displacement_std_px, 0.5);
    const size_t pole_bin = 1;  // thickness 2-4 px
    ASSERT_GT(e.objects[pole_bin], 0u);
    EXPECT_EQ(e.objects_missed[pole_bin], k < 0 ? e.objects[pole_bin] : 0u);
  }
}

// A blob in open ground is a false obstacle with its radius; one touching the car is a boundary
// error, not a false obstacle.
TEST(SegmentationErrors, FalseObstaclesAreCountedInOpenGroundOnly) {
  cv::Mat seg = labels();
  cv::circle(seg, {300, 150}, 6, cv::Scalar(kMaskObstacle), cv::FILLED);
  cv::circle(seg, {92, 200}, 4, cv::Scalar(kMaskObstacle), cv::FILLED);
  SegmentationErrorMeter meter;
  meter.add(0, labels(), seg);
  const SegmentationErrors e = meter.result();
  EXPECT_EQ(e.false_obstacles_per_frame, 1.0);
  EXPECT_NEAR(e.false_obstacle_radius_px, 6.0, 0.5);
  EXPECT_GT(e.displacement_mean_px, 0.0);  // the blob at the car moves its boundary out (elsewhere 0)
}

// A noise field repeated frame after frame is perfectly correlated in time; the spatial
// correlation of a smooth displacement falls with distance.
TEST(SegmentationErrors, CorrelationsInTimeAndSpace) {
  cv::Mat wavy(384, 384, CV_8UC1, cv::Scalar(kMaskFree));
  for (int u = 0; u < 384; ++u) {
    const int edge = 100 + static_cast<int>(std::lround(4.0 * std::sin(u / 10.0)));
    wavy(cv::Rect(u, 0, 1, edge)).setTo(kMaskObstacle);
  }
  cv::Mat straight(384, 384, CV_8UC1, cv::Scalar(kMaskFree));
  straight(cv::Rect(0, 0, 384, 100)).setTo(kMaskObstacle);
  SegmentationErrorOptions o;
  o.lags_frames = {1, 2};
  o.correlation_distances_px = {4, 32};
  SegmentationErrorMeter meter(o);
  for (uint64_t f = 0; f < 4; ++f) meter.add(f, straight, wavy);
  const SegmentationErrors e = meter.result();
  EXPECT_GT(e.temporal_correlation[0], 0.99);
  EXPECT_GT(e.temporal_correlation[1], 0.99);
  EXPECT_GT(e.spatial_correlation[0], 0.8);  // sin(u / 10): cos(0.4) = 0.92 at 4 px
  EXPECT_LT(e.spatial_correlation[1], 0.2);  // cos(3.2) < 0
  EXPECT_NEAR(e.displacement_std_px, 4.0 / std::sqrt(2.0), 0.4);
}

// Merging two meters gives the counts of one meter over both sequences (no pair across them).
TEST(SegmentationErrors, MergePoolsCounts) {
  SegmentationErrorMeter a, b, both;
  a.add(0, labels(), moved(labels(), 2));
  b.add(0, labels(), moved(labels(), -2));
  both.add(0, labels(), moved(labels(), 2));
  both.add(100, labels(), moved(labels(), -2));
  a.merge(b);
  const SegmentationErrors m = a.result(), s = both.result();
  EXPECT_EQ(m.frames, 2u);
  EXPECT_EQ(m.boundary_pixels, s.boundary_pixels);
  EXPECT_DOUBLE_EQ(m.displacement_mean_px, s.displacement_mean_px);
  EXPECT_DOUBLE_EQ(m.displacement_std_px, s.displacement_std_px);
  EXPECT_EQ(m.objects_missed, s.objects_missed);
}

TEST(SegmentationErrors, FramesOutOfOrderAreRefused) {
  SegmentationErrorMeter meter;
  meter.add(5, labels(), labels());
  EXPECT_THROW(meter.add(5, labels(), labels()), std::exception);
  EXPECT_THROW(meter.add(6, labels(), cv::Mat(10, 10, CV_8UC1)), std::exception);
}

}  // namespace
}  // namespace vilivo::eval
