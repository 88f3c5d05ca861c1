#include "vilivo/frontend/ground_features.h"

#include <opencv2/imgproc.hpp>

#include "vilivo/core/error.h"
#include "vilivo/frontend/exact_grey.h"

namespace vilivo {

OrbParams GroundFeatureParams::orb() const {
  OrbParams o;
  o.max_features = max_features;
  o.scale_factor = scale_factor;
  o.levels = levels;
  o.edge_threshold = edge_threshold;
  o.patch_size = patch_size;
  o.fast_threshold = fast_threshold;
  return o;
}

GroundFeatureExtractor::GroundFeatureExtractor(const BevGrid& grid, const GroundFeatureParams& params)
    : grid_(grid), params_(params), orb_(params.orb(), cv::Size(grid.size(), grid.size())) {}

GroundFeatures GroundFeatureExtractor::extract(const cv::Mat& surround_view,
                                               const cv::Mat& free_space) const {
  VILIVO_CHECK(surround_view.type() == CV_8UC3 || surround_view.type() == CV_8UC1);
  VILIVO_CHECK(free_space.type() == CV_8UC1 && free_space.size() == surround_view.size());
  GroundFeatures out;
  out.roi = free_space == 255;
  if (params_.mask_margin_px > 0) {
    const int k = 2 * params_.mask_margin_px + 1;
    cv::erode(out.roi, out.roi, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)),
              cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  cv::Mat grey;
  if (surround_view.channels() == 3) bgrToGrey(surround_view, &grey);  // cv::cvtColor's values
  else grey = surround_view;
  std::vector<cv::KeyPoint> kps;
  orb_.detectAndCompute(grey, out.roi, kps, out.descriptors);
  out.features.reserve(kps.size());
  for (const cv::KeyPoint& kp : kps)
    out.features.push_back({kp, grid_.pixelToBase(Eigen::Vector2d(kp.pt.x, kp.pt.y))});
  return out;
}

}  // namespace vilivo
