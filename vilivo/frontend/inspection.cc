#include "vilivo/frontend/inspection.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

#include "vilivo/core/error.h"
#include "vilivo/frontend/surround_view.h"

namespace vilivo {

namespace {

void tint(cv::Vec3b* p, const cv::Vec3b& colour, double alpha) {
  for (int k = 0; k < 3; ++k)
    (*p)[k] = cv::saturate_cast<uint8_t>((1 - alpha) * (*p)[k] + alpha * colour[k]);
}

}  // namespace

cv::Mat drawMaskOverlay(const cv::Mat& surround_view, const cv::Mat& mask,
                        const cv::Mat& reference) {
  VILIVO_CHECK(surround_view.type() == CV_8UC3 && mask.type() == CV_8UC1 &&
               mask.size() == surround_view.size());
  const bool ref = !reference.empty();
  if (ref) VILIVO_CHECK(reference.type() == CV_8UC1 && reference.size() == mask.size());
  cv::Mat out = surround_view.clone();
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u) {
      cv::Vec3b& p = out.at<cv::Vec3b>(v, u);
      const uint8_t m = mask.at<uint8_t>(v, u);
      if (m == kMaskUnobserved) {
        tint(&p, {160, 60, 0}, 0.4);
        continue;
      }
      const bool obst = m == kMaskObstacle;
      if (ref && reference.at<uint8_t>(v, u) != kMaskUnobserved) {
        const bool ref_obst = reference.at<uint8_t>(v, u) == kMaskObstacle;
        if (obst && !ref_obst) tint(&p, {0, 220, 255}, 0.55);        // false obstacle
        else if (!obst && ref_obst) tint(&p, {255, 0, 255}, 0.55);   // missed obstacle
        else if (obst) tint(&p, {0, 0, 255}, 0.45);
      } else if (obst) {
        tint(&p, {0, 0, 255}, 0.45);
      }
    }
  return out;
}

cv::Mat drawScan(const BevGrid& grid, const cv::Mat& mask, const LaserScan& scan,
                 const LaserScan* reference) {
  VILIVO_CHECK(mask.type() == CV_8UC1 && mask.rows == grid.size() && mask.cols == grid.size());
  cv::Mat out(mask.size(), CV_8UC3);
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u) {
      const uint8_t m = mask.at<uint8_t>(v, u);
      out.at<cv::Vec3b>(v, u) = m == kMaskObstacle ? cv::Vec3b(30, 30, 30)
                                : m == kMaskFree   ? cv::Vec3b(170, 170, 170)
                                                   : cv::Vec3b(120, 90, 60);
    }
  const Eigen::Vector2d o = grid.baseToPixel(scan.origin_B);
  const cv::Point op(static_cast<int>(std::lround(o.x())), static_cast<int>(std::lround(o.y())));
  for (int r = 1; r < 12; ++r)
    cv::circle(out, op, static_cast<int>(std::lround(r / grid.metresPerPixel())),
               cv::Scalar(140, 140, 140), 1, cv::LINE_AA);
  const auto plot = [&](const LaserScan& s, const cv::Scalar& colour, int radius) {
    for (size_t i = 0; i < s.size(); ++i) {
      if (!s.valid[i]) continue;
      const Eigen::Vector2d px = grid.baseToPixel(s.point_B(i));
      cv::circle(out, cv::Point(static_cast<int>(std::lround(px.x())),
                                static_cast<int>(std::lround(px.y()))),
                 radius, colour, cv::FILLED, cv::LINE_AA);
    }
  };
  if (reference) plot(*reference, cv::Scalar(0, 0, 230), 3);
  plot(scan, cv::Scalar(0, 200, 0), 2);
  cv::drawMarker(out, op, cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 10, 1);
  return out;
}

cv::Mat drawFeatures(const cv::Mat& surround_view, const GroundFeatures& features) {
  VILIVO_CHECK(surround_view.type() == CV_8UC3);
  cv::Mat out = surround_view.clone();
  if (!features.roi.empty()) {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(features.roi.clone(), contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(out, contours, -1, cv::Scalar(255, 160, 0), 1, cv::LINE_AA);
  }
  for (const GroundFeature& f : features.features)
    cv::circle(out, f.keypoint.pt, std::max(2, static_cast<int>(f.keypoint.size / 4)),
               cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
  return out;
}

}  // namespace vilivo
