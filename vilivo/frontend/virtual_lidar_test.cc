#include "vilivo/frontend/virtual_lidar.h"

#include <gtest/gtest.h>

#include <cmath>

#include "vilivo/frontend/surround_view.h"

namespace vilivo {
namespace {

const BevGrid kGrid(Eigen::Vector2d(1.35, 0.0));  // the default rig's footprint centre

cv::Mat allFree() { return cv::Mat(384, 384, CV_8UC1, cv::Scalar(kMaskFree)); }

// Obstacle wherever pred(p_B).
template <class F>
cv::Mat maskWhere(F pred) {
  cv::Mat m = allFree();
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u)
      if (pred(kGrid.pixelToBase(Eigen::Vector2d(u, v)))) m.at<uint8_t>(v, u) = kMaskObstacle;
  return m;
}

TEST(VirtualLidarTest, FreeSpaceEverywhereGivesNoReadings) {
  const VirtualLidar lidar(kGrid);
  EXPECT_EQ(lidar.binCount(), 360);
  cv::Mat m = allFree();
  // The footprint (unobserved) is not an obstacle either.
  m(cv::Rect(170, 150, 40, 80)).setTo(kMaskUnobserved);
  const LaserScan s = lidar.scan(m);
  EXPECT_EQ(s.size(), 360u);
  EXPECT_EQ(s.validCount(), 0u);
}

// A wall across the road 5 m ahead of the rear axle: every valid reading lies on the last free
// row before it, and the rays that reach it inside the 10 px border margin are all valid.
TEST(VirtualLidarTest, WallAheadGivesItsDistance) {
  const VirtualLidar lidar(kGrid);
  const LaserScan s = lidar.scan(maskWhere([](const Eigen::Vector2d& p) { return p.x() >= 5.0; }));
  size_t n = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    if (!s.valid[i]) continue;
    ++n;
    const Eigen::Vector2d p = s.point_B(i);
    EXPECT_GE(p.x(), 5.0 - kGrid.metresPerPixel()) << i;
    EXPECT_LT(p.x(), 5.0) << i;
    // The nearest point of the bin: within a pixel of the wall's distance at the bin's edge
    // nearer to the axis.
    EXPECT_LE(s.range[i], 5.0 / std::cos(std::abs(lidar.binCentre(i)) - 0.5 * M_PI / 180) + 0.06);
    // The kept point lies in its bin.
    EXPECT_GE(s.theta[i], lidar.binCentre(i) - 0.5 * M_PI / 180 - 1e-12);
    EXPECT_LT(s.theta[i], lidar.binCentre(i) + 0.5 * M_PI / 180 + 1e-12);
  }
  // The wall spans |y| < 7.65 - 10 px * 0.03984 = 7.25 m inside the margin: bearings up to
  // atan2(7.25, 4.98) = 55.5 degrees on each side.
  EXPECT_GE(n, 108u);
  EXPECT_LE(n, 112u);
  for (size_t i = 1; i < s.size(); ++i) EXPECT_LT(s.theta[i - 1], s.theta[i]);
}

// The kernel-2 opening removes obstacles one pixel thick and does not move the others; the area
// threshold removes components under 50 px; a 10 x 10 obstacle survives unshifted.
TEST(VirtualLidarTest, MorphologyRemovesSmallObstaclesWithoutShifting) {
  const VirtualLidar lidar(kGrid);
  cv::Mat m = allFree();
  m.at<uint8_t>(50, 50) = kMaskObstacle;                      // a speck
  m(cv::Rect(100, 60, 200, 1)).setTo(kMaskObstacle);          // a one-pixel line
  m(cv::Rect(80, 200, 6, 6)).setTo(kMaskObstacle);            // 36 px: below the area threshold
  m(cv::Rect(250, 250, 10, 10)).setTo(kMaskObstacle);         // 100 px: kept
  m(cv::Rect(300, 100, 30, 30)).setTo(kMaskObstacle);         // a block with a free hole
  m(cv::Rect(310, 110, 4, 4)).setTo(kMaskFree);               // 16 px hole: filled
  const cv::Mat clean = lidar.cleanFreeSpace(m);
  cv::Mat want = allFree();
  want(cv::Rect(250, 250, 10, 10)).setTo(0);
  want(cv::Rect(300, 100, 30, 30)).setTo(0);
  EXPECT_EQ(cv::countNonZero(clean != want), 0);
}

// Points within 10 px of the border are not readings: an obstacle band along the image's left
// edge 5 px wide gives none, one whose free edge is 15 px from the border gives readings.
TEST(VirtualLidarTest, DropsPointsNearTheBorder) {
  const VirtualLidar lidar(kGrid);
  cv::Mat near = allFree(), far = allFree();
  near(cv::Rect(0, 0, 5, 384)).setTo(kMaskObstacle);
  far(cv::Rect(0, 0, 15, 384)).setTo(kMaskObstacle);
  EXPECT_EQ(lidar.scan(near).validCount(), 0u);
  const VirtualLidar::Result r = lidar.process(far);
  EXPECT_GT(r.scan.validCount(), 30u);
  for (const cv::Point& p : r.contour_px) {
    EXPECT_GE(p.x, 10);
    EXPECT_GE(p.y, 10);
    EXPECT_LT(p.x, 374);
    EXPECT_LT(p.y, 374);
  }
}

// The origin moves the ranges: a round obstacle of radius 1 m centred 4 m to the left of the
// scan origin is 3 m away (less up to a pixel's diagonal) in the bin towards it.
TEST(VirtualLidarTest, ScanOriginAndRoundObstacle) {
  VirtualLidarParams p;
  p.origin_B = Eigen::Vector2d(1.0, -1.0);
  const VirtualLidar lidar(kGrid, p);
  const Eigen::Vector2d c(1.0, 3.0);
  const LaserScan s =
      lidar.scan(maskWhere([&](const Eigen::Vector2d& q) { return (q - c).norm() <= 1.0; }));
  const int bin = static_cast<int>(std::floor((M_PI / 2 + M_PI) / (M_PI / 180)));
  ASSERT_TRUE(s.valid[bin]);
  EXPECT_LT(s.range[bin], 3.0);
  EXPECT_GT(s.range[bin], 3.0 - 1.5 * kGrid.metresPerPixel());
  // The obstacle subtends 2 * asin(1/4) = 29 degrees: about 29 valid bins.
  EXPECT_GE(s.validCount(), 27u);
  EXPECT_LE(s.validCount(), 31u);
  for (const Eigen::Vector2d& q : s.points_B()) EXPECT_NEAR((q - c).norm(), 1.0, 0.06);
}

}  // namespace
}  // namespace vilivo
