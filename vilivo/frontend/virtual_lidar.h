// The virtual LiDAR (paper, "Virtual LiDAR" and "Virtual LiDAR settings"): a planar scan from the
// contours of the free space in the bird's-eye mask.
//
//  1. Free = every pixel that is not an obstacle (the footprint and unseen ground count as free,
//     so that they make no contour).
//  2. Morphological opening of the obstacles with a kernel of 2 ("to remove separate small
//     obstacles"); the 2 x 2 kernel's erosion and dilation use mirrored anchors so the opening
//     does not shift the image by a pixel.
//  3. Obstacle components under 50 px of area become free ("too small obstacles in large free
//     space areas"), and free islands under 50 px become obstacle (8-connectivity).
//  4. The contours of the free space (cv::findContours, all contours, every point): free pixels
//     on the boundary.
//  5. Contour points within 10 px of the image border are dropped (the border is not an
//     obstacle).
//  6. Pixels to metres in B through the BevGrid similarity (0.03984 m/px).
//  7. Points grouped in 1 degree bins of bearing about the scan origin; the nearest of each bin is
//     the bin's reading. Bins without a point are invalid.
#pragma once

#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <vector>

#include "vilivo/core/bev_grid.h"
#include "vilivo/frontend/laser_scan.h"

namespace vilivo {

struct VirtualLidarParams {
  int opening_kernel = 2;          // px; 0 or 1 disables the opening
  int min_obstacle_area = 50;      // px; smaller obstacle components are removed
  int min_free_area = 50;          // px; smaller free islands are filled
  int border_margin = 10;          // px; contour points closer to the border are dropped
  double bin_deg = 1.0;            // angular bin; 360 / bin_deg must be an integer
  Eigen::Vector2d origin_B = Eigen::Vector2d::Zero();  // scan origin in B (the rear axle centre)
};

class VirtualLidar final {
 public:
  struct Result {
    cv::Mat free_space;                  // CV_8UC1, 255 free, 0 obstacle, after steps 1-3
    std::vector<cv::Point> contour_px;   // contour points kept after step 5
    LaserScan scan;
  };

  explicit VirtualLidar(const BevGrid& grid, const VirtualLidarParams& params = {});

  const VirtualLidarParams& params() const { return params_; }
  int binCount() const { return bins_; }
  double binCentre(int i) const;  // radians, in [-pi, pi)

  // mask: CV_8UC1 of the grid's size, 0 = obstacle, anything else free (kMaskFree,
  // kMaskUnobserved; the simulator's exact free space has the same values).
  Result process(const cv::Mat& mask, double timestamp = 0.0) const;
  LaserScan scan(const cv::Mat& mask, double timestamp = 0.0) const {
    return process(mask, timestamp).scan;
  }

  // Steps 1-3 alone.
  cv::Mat cleanFreeSpace(const cv::Mat& mask) const;

 private:
  BevGrid grid_;
  VirtualLidarParams params_;
  int bins_;
};

}  // namespace vilivo
