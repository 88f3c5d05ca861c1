#include "vilivo/frontend/virtual_lidar.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "vilivo/core/error.h"
#include "vilivo/frontend/run_components.h"

namespace vilivo {

namespace {

// Sets to `fill` the 8-connected components of the pixels equal to fg_value smaller than
// min_area.
void removeSmallComponents(cv::Mat* img, uint8_t fg_value, int min_area, uint8_t fill) {
  if (min_area <= 1) return;
  const RunComponents components(*img, fg_value);
  std::vector<int> area(components.count(), 0);
  for (const RunComponents::Run& run : components.runs()) area[run.component] += run.end - run.begin;
  std::vector<uint8_t> small(components.count(), 0);
  bool any = false;
  for (int i = 0; i < components.count(); ++i)
    if (area[i] < min_area) small[i] = any = 1;
  if (any) components.fill(small, fill, img);
}

}  // namespace

VirtualLidar::VirtualLidar(const BevGrid& grid, const VirtualLidarParams& params)
    : grid_(grid), params_(params) {
  const double n = 360.0 / params.bin_deg;
  VILIVO_CHECK_MSG(params.bin_deg > 0 && std::abs(n - std::round(n)) < 1e-9,
                   "360 / bin_deg must be an integer, bin_deg = " << params.bin_deg);
  bins_ = static_cast<int>(std::round(n));
}

double VirtualLidar::binCentre(int i) const {
  return -M_PI + (i + 0.5) * (2.0 * M_PI / bins_);
}

cv::Mat VirtualLidar::cleanFreeSpace(const cv::Mat& mask) const {
  VILIVO_CHECK(mask.type() == CV_8UC1 && mask.rows == grid_.size() && mask.cols == grid_.size());
  cv::Mat obstacle = mask == 0;  // 255 obstacle, 0 free
  const int k = params_.opening_kernel;
  if (k >= 2) {
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));
    // Erosion and dilation with mirrored anchors: the opening of the set, not a shifted one.
    const int a = (k - 1) / 2;
    cv::Mat eroded;
    cv::erode(obstacle, eroded, kernel, cv::Point(a, a));
    cv::dilate(eroded, obstacle, kernel, cv::Point(k - 1 - a, k - 1 - a));
  }
  cv::Mat free_space;
  cv::bitwise_not(obstacle, free_space);  // 255 free, 0 obstacle
  removeSmallComponents(&free_space, 0, params_.min_obstacle_area, 255);
  removeSmallComponents(&free_space, 255, params_.min_free_area, 0);
  return free_space;
}

VirtualLidar::Result VirtualLidar::process(const cv::Mat& mask, double timestamp) const {
  Result r;
  r.free_space = cleanFreeSpace(mask);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(r.free_space.clone(), contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);

  const int N = grid_.size(), m = params_.border_margin;
  LaserScan& s = r.scan;
  s.timestamp = timestamp;
  s.origin_B = params_.origin_B;
  s.theta.resize(bins_);
  s.range.assign(bins_, std::numeric_limits<double>::infinity());
  s.valid.assign(bins_, 0);
  for (int i = 0; i < bins_; ++i) s.theta[i] = binCentre(i);
  // A contour pixel may appear in several contours (or twice in one): count it once.
  cv::Mat seen(N, N, CV_8UC1, cv::Scalar(0));
  const double bin_rad = 2.0 * M_PI / bins_;
  for (const auto& contour : contours) {
    for (const cv::Point& p : contour) {
      if (p.x < m || p.y < m || p.x >= N - m || p.y >= N - m) continue;
      uint8_t& flag = seen.at<uint8_t>(p.y, p.x);
      if (flag) continue;
      flag = 1;
      r.contour_px.push_back(p);
      const Eigen::Vector2d d = grid_.pixelToBase(Eigen::Vector2d(p.x, p.y)) - s.origin_B;
      const double range = d.norm();
      if (range <= 0.0) continue;
      double th = std::atan2(d.y(), d.x());
      if (th >= M_PI) th -= 2.0 * M_PI;  // bearings in [-pi, pi): theta stays increasing
      const int bin = std::clamp(static_cast<int>(std::floor((th + M_PI) / bin_rad)), 0, bins_ - 1);
      if (range < s.range[bin]) {
        s.range[bin] = range;
        s.theta[bin] = th;
        s.valid[bin] = 1;
      }
    }
  }
  for (int i = 0; i < bins_; ++i)
    if (!s.valid[i]) s.range[i] = std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace vilivo
