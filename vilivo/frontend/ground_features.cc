#include "vilivo/frontend/ground_features.h"

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "vilivo/core/error.h"

namespace vilivo {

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
  if (surround_view.channels() == 3) cv::cvtColor(surround_view, grey, cv::COLOR_BGR2GRAY);
  else grey = surround_view;
  cv::Ptr<cv::ORB> orb = cv::ORB::create(params_.max_features, params_.scale_factor,
                                         params_.levels, params_.edge_threshold, 0, 2,
                                         cv::ORB::HARRIS_SCORE, params_.patch_size,
                                         params_.fast_threshold);
  std::vector<cv::KeyPoint> kps;
  orb->detectAndCompute(grey, out.roi, kps, out.descriptors);
  out.features.reserve(kps.size());
  for (const cv::KeyPoint& kp : kps)
    out.features.push_back({kp, grid_.pixelToBase(Eigen::Vector2d(kp.pt.x, kp.pt.y))});
  return out;
}

}  // namespace vilivo
