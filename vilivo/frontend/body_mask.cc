#include "vilivo/frontend/body_mask.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vilivo {

namespace {

// The entry distance of the ray c + t d into the axis-aligned box [lo, hi], or infinity.
double rayBox(const Eigen::Vector3d& c, const Eigen::Vector3d& d, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d(k)) < 1e-12) {
      if (c(k) < lo(k) || c(k) > hi(k)) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (lo(k) - c(k)) / d(k), b = (hi(k) - c(k)) / d(k);
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

}  // namespace

std::vector<Eigen::Vector2d> bodyMaskFromVehicle(const RigCamera& cam, const VehicleParams& v, const BodyMaskOptions& o) {
  const CameraModel& m = *cam.model;
  const Eigen::Vector3d c = cam.T_B_C.translation();
  const double x0 = -v.rear_overhang, x1 = v.length - v.rear_overhang, hw = 0.5 * v.width;
  const Eigen::Vector3d lo(x0, -hw, 0.0), hi(x1, hw, o.body_height_m);
  const bool inside_box = (c.array() > lo.array()).all() && (c.array() < hi.array()).all();
  const int cols = static_cast<int>(std::ceil(m.width() / o.step_px)) + 1;
  const int rows = static_cast<int>(std::ceil(m.height() / o.step_px)) + 1;
  cv::Mat mask = cv::Mat::zeros(rows + 2, cols + 2, CV_8UC1);  // a border of zeros for the outline
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const Eigen::Vector2d px(std::min(i * o.step_px, m.width() - 1.0), std::min(j * o.step_px, m.height() - 1.0));
      Eigen::Vector3d b;
      if (!m.unproject(px, &b)) continue;
      const Eigen::Vector3d d = cam.T_B_C.linear() * b;
      bool body = false;
      if (d.z() < 0.0) {
        const Eigen::Vector2d g = c.head<2>() + (-c.z() / d.z()) * d.head<2>();
        body = g.x() > x0 - o.margin_m && g.x() < x1 + o.margin_m && std::abs(g.y()) < hw + o.margin_m;
      }
      if (!body && !inside_box) {
        const double t = rayBox(c, d, lo, hi);
        const double t_ground = d.z() < 0.0 ? -c.z() / d.z() : std::numeric_limits<double>::infinity();
        body = t < t_ground;
      }
      if (body) mask.at<uint8_t>(j + 1, i + 1) = 255;
    }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  if (contours.empty()) return {};
  const auto largest = std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
  std::vector<cv::Point2f> outline, simple;
  for (const cv::Point& p : *largest)
    outline.emplace_back(static_cast<float>((p.x - 1) * o.step_px), static_cast<float>((p.y - 1) * o.step_px));
  cv::approxPolyDP(outline, simple, o.tolerance_px, /*closed=*/true);
  std::vector<Eigen::Vector2d> out;
  for (const cv::Point2f& p : simple)
    out.emplace_back(std::clamp<double>(p.x, -0.5, m.width() - 0.5), std::clamp<double>(p.y, -0.5, m.height() - 0.5));
  if (out.size() < 3) return {};
  return out;
}

}  // namespace vilivo
