#include "vilivo/frontend/ground_features.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "vilivo/core/counter_rng.h"
#include "vilivo/frontend/surround_view.h"

namespace vilivo {
namespace {

// Asphalt-like grain: blurred seeded noise.
cv::Mat texture() {
  cv::Mat g(384, 384, CV_8UC1);
  for (int v = 0; v < 384; ++v)
    for (int u = 0; u < 384; ++u)
      g.at<uint8_t>(v, u) = static_cast<uint8_t>(
          CounterRng(3, RandomStream::kSensorNoise, 0, 0, v * 384 + u).uniform() * 255);
  cv::GaussianBlur(g, g, cv::Size(5, 5), 1.2);
  cv::Mat bgr;
  cv::cvtColor(g, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

// Every feature lies in the free space eroded by the margin (none on obstacles, the footprint or
// within the margin of them), at most 500, and its ground point is the BevGrid image of its pixel.
TEST(GroundFeaturesTest, OnlyInsideTheErodedFreeSpace) {
  const BevGrid grid(Eigen::Vector2d(1.35, 0.0));
  cv::Mat mask(384, 384, CV_8UC1, cv::Scalar(kMaskFree));
  mask(cv::Rect(0, 0, 384, 120)).setTo(kMaskObstacle);
  mask(cv::Rect(162, 132, 60, 120)).setTo(kMaskUnobserved);
  const GroundFeatureExtractor fx(grid);
  const GroundFeatures f = fx.extract(texture(), mask);
  EXPECT_GT(f.features.size(), 400u);
  EXPECT_LE(f.features.size(), 500u);
  ASSERT_EQ(f.descriptors.rows, static_cast<int>(f.features.size()));
  EXPECT_EQ(f.descriptors.cols, 32);
  cv::Mat dist;  // distance to the nearest pixel that is not free
  cv::distanceTransform(mask == kMaskFree, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  for (const GroundFeature& g : f.features) {
    const int u = static_cast<int>(std::lround(g.keypoint.pt.x));
    const int v = static_cast<int>(std::lround(g.keypoint.pt.y));
    ASSERT_TRUE(u >= 0 && v >= 0 && u < 384 && v < 384);
    // Higher pyramid levels see a resized mask: allow a pixel of slack on the 3 px margin.
    EXPECT_GE(dist.at<float>(v, u), 2.0f) << u << "," << v << " octave " << g.keypoint.octave;
    const Eigen::Vector2d want = grid.pixelToBase(Eigen::Vector2d(g.keypoint.pt.x, g.keypoint.pt.y));
    EXPECT_EQ(g.p_B, want);
  }
}

TEST(GroundFeaturesTest, NoFreeSpaceNoFeatures) {
  const BevGrid grid(Eigen::Vector2d(1.35, 0.0));
  const cv::Mat mask(384, 384, CV_8UC1, cv::Scalar(kMaskObstacle));
  EXPECT_TRUE(GroundFeatureExtractor(grid).extract(texture(), mask).features.empty());
}

}  // namespace
}  // namespace vilivo
