// Feature points on the ground (paper, "Semantic Segmentation for Region of Interest" and "VO
// settings"): about 500 ORB points of the surround view, detected only inside the free-space
// mask eroded by a margin (so that no point sits on an obstacle edge, where the inverse
// perspective mapping smears anything that stands above the ground), each carried to its metric
// ground point in B through the BevGrid similarity.
#pragma once

#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <vector>

#include "vilivo/core/bev_grid.h"
#include "vilivo/frontend/masked_orb.h"

namespace vilivo {

struct GroundFeature {
  cv::KeyPoint keypoint;  // in bird's-eye pixels (pt, size, angle, response, octave)
  Eigen::Vector2d p_B;    // the ground point in B, metres (z = 0)
};

struct GroundFeatures {
  std::vector<GroundFeature> features;
  cv::Mat descriptors;  // CV_8U, one 32-byte ORB descriptor per feature, row i for features[i]
  cv::Mat roi;          // CV_8UC1, 255 where detection was allowed (the eroded free space)
};

struct GroundFeatureParams {
  int max_features = 500;
  int mask_margin_px = 3;     // erosion of the free space before detection
  float scale_factor = 1.2f;  // ORB pyramid
  int levels = 4;             // the bird's-eye view is metric: few scales are needed
  int fast_threshold = 12;    // ground texture is low-contrast
  int edge_threshold = 19;    // px from the image border; also the ORB patch radius
  int patch_size = 19;

  OrbParams orb() const;  // the detector's share of these
};

class GroundFeatureExtractor final {
 public:
  explicit GroundFeatureExtractor(const BevGrid& grid, const GroundFeatureParams& params = {});
  // surround_view: CV_8UC3 (or CV_8UC1); free_space: CV_8UC1 of the same size, free where 255
  // (a segmenter's mask; kMaskUnobserved and kMaskObstacle are both excluded).
  GroundFeatures extract(const cv::Mat& surround_view, const cv::Mat& free_space) const;
  const GroundFeatureParams& params() const { return params_; }

 private:
  BevGrid grid_;
  GroundFeatureParams params_;
  MaskedOrb orb_;  // cv::ORB's features to the bit, HARRIS_SCORE, WTA_K 2
};

}  // namespace vilivo
