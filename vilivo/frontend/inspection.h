// Pictures of the front end's stages, for `vilivo frontend`, the docs and the dashboard. All are
// CV_8UC3 BGR images of the bird's-eye size.
#pragma once

#include <opencv2/core.hpp>

#include "vilivo/core/bev_grid.h"
#include "vilivo/frontend/ground_features.h"
#include "vilivo/frontend/laser_scan.h"

namespace vilivo {

// The surround view with obstacles tinted red (as the paper's Fig. 3) and unobserved ground
// tinted blue; with `reference` (an exact mask), false obstacles are tinted yellow and missed
// obstacles magenta instead.
cv::Mat drawMaskOverlay(const cv::Mat& surround_view, const cv::Mat& mask,
                        const cv::Mat& reference = cv::Mat());

// The free space (grey) and obstacles (black) with the scan points in green, the scan origin and
// a ring every metre; a reference scan, when given, in red below.
cv::Mat drawScan(const BevGrid& grid, const cv::Mat& mask, const LaserScan& scan,
                 const LaserScan* reference = nullptr);

// The surround view with each feature as a circle of its size, and the detection region's edge.
cv::Mat drawFeatures(const cv::Mat& surround_view, const GroundFeatures& features);

}  // namespace vilivo
