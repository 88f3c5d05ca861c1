#include "vilivo/frontend/surround_view_check.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace vilivo {

cv::Mat singleCameraView(const SurroundView& view, size_t camera, const cv::Mat& image, cv::Mat* dominant) {
  const int n = view.size();
  cv::Mat map_x(n, n, CV_32F, cv::Scalar(-1)), map_y(n, n, CV_32F, cv::Scalar(-1));
  if (dominant) *dominant = cv::Mat::zeros(n, n, CV_8UC1);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u)
      for (const SurroundView::Tap& t : view.views(u, v)) {
        if (t.camera != static_cast<int>(camera)) continue;
        map_x.at<float>(v, u) = static_cast<float>(t.px.x());
        map_y.at<float>(v, u) = static_cast<float>(t.px.y());
        if (dominant && t.weight >= 0.5) dominant->at<uint8_t>(v, u) = 255;
      }
  cv::Mat out;
  cv::remap(image, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return out;
}

std::vector<cv::Point2f> checkerCorners(const cv::Mat& grey, const cv::Mat& where, int d, double min_contrast) {
  cv::Mat blurred;
  cv::GaussianBlur(grey, blurred, cv::Size(3, 3), 0.8);
  cv::Mat score(grey.size(), CV_32F, cv::Scalar(0));
  for (int v = d; v < grey.rows - d; ++v)
    for (int u = d; u < grey.cols - d; ++u) {
      if (!where.at<uint8_t>(v, u)) continue;
      const float tl = blurred.at<uint8_t>(v - d, u - d), br = blurred.at<uint8_t>(v + d, u + d);
      const float tr = blurred.at<uint8_t>(v - d, u + d), bl = blurred.at<uint8_t>(v + d, u - d);
      // The straight neighbours sit on the square's edges: between the two colours.
      const float up = blurred.at<uint8_t>(v - d, u), down = blurred.at<uint8_t>(v + d, u);
      const float left = blurred.at<uint8_t>(v, u - d), right = blurred.at<uint8_t>(v, u + d);
      const float contrast = std::abs(0.5f * (tl + br) - 0.5f * (tr + bl));
      const float disagreement = std::abs(tl - br) + std::abs(tr - bl);
      const float mid = 0.25f * (tl + br + tr + bl);
      const float edges = std::abs(0.25f * (up + down + left + right) - mid);
      const float s = contrast - disagreement - edges;
      if (contrast >= min_contrast && s > 0.5f * contrast) score.at<float>(v, u) = s;
    }
  // Local maxima one quarter square apart.
  cv::Mat dilated;
  cv::dilate(score, dilated, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * d + 1, 2 * d + 1)));
  std::vector<cv::Point2f> corners;
  for (int v = 0; v < grey.rows; ++v)
    for (int u = 0; u < grey.cols; ++u) {
      const float s = score.at<float>(v, u);
      if (s > 0 && s >= dilated.at<float>(v, u)) corners.emplace_back(static_cast<float>(u), static_cast<float>(v));
    }
  if (!corners.empty())
    cv::cornerSubPix(grey, corners, cv::Size(d, d), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
  return corners;
}

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

SurroundViewCheck checkSurroundView(const SurroundView& view, const std::vector<cv::Mat>& images,
                                    const SurroundViewCheckOptions& o) {
  const double m_per_px = view.grid().metresPerPixel();
  const double square_px = o.square_m / m_per_px;
  const size_t cams = view.cameraCount();
  std::vector<std::vector<cv::Point2f>> corners(cams);
  std::vector<cv::Mat> seen(cams), dominant(cams);
  SurroundViewCheck r;
  for (size_t c = 0; c < cams; ++c) {
    cv::Mat grey;
    const cv::Mat own = singleCameraView(view, c, images[c], &dominant[c]);
    cv::cvtColor(own, grey, cv::COLOR_BGR2GRAY);
    // Where the camera sees the ground at all (a tap of its own), shrunk past the feather.
    cv::Mat any = grey > 0;
    cv::erode(any, seen[c], cv::Mat(), cv::Point(-1, -1), static_cast<int>(std::ceil(0.5 * square_px)));
    corners[c] = checkerCorners(grey, seen[c], std::max(2, static_cast<int>(std::lround(0.3 * square_px))),
                                o.min_contrast);
    if (o.pictures) {
      cv::Mat img = own.clone();
      for (const cv::Point2f& p : corners[c])
        cv::circle(img, p, 2, dominant[c].at<uint8_t>(cvRound(p.y), cvRound(p.x)) ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 0, 0),
                   -1);
      r.pictures.push_back(img);
    }
    BandSquares b;
    b.camera = view.cameraName(c);
    // Neighbours one square apart along the view's rows (B's y) and columns (B's x): the corners'
    // offsets within 20 % of a square of (1, 0) or (0, 1) squares.
    std::vector<double> along_x, along_y;
    for (const cv::Point2f& p : corners[c]) {
      if (!dominant[c].at<uint8_t>(cvRound(p.y), cvRound(p.x))) continue;
      ++b.corners;
      for (const cv::Point2f& q : corners[c]) {
        const double du = q.x - p.x, dv = q.y - p.y;
        if (du > 0.8 * square_px && du < 1.2 * square_px && std::abs(dv) < 0.2 * square_px)
          along_y.push_back(std::hypot(du, dv) * m_per_px);
        if (dv > 0.8 * square_px && dv < 1.2 * square_px && std::abs(du) < 0.2 * square_px)
          along_x.push_back(std::hypot(du, dv) * m_per_px);
      }
    }
    b.pairs = along_x.size() + along_y.size();
    b.square_x_m = median(along_x);
    b.square_y_m = median(along_y);
    std::vector<double> all = along_x;
    all.insert(all.end(), along_y.begin(), along_y.end());
    b.square_m = median(all);
    r.bands.push_back(b);
  }
  // The seams: neighbouring cameras' corners matched where both see the ground.
  const auto index = [&](const char* name) {
    for (size_t c = 0; c < cams; ++c)
      if (view.cameraName(c) == name) return static_cast<int>(c);
    return -1;
  };
  for (const auto& [a_name, b_name] : std::vector<std::pair<const char*, const char*>>{
           {"front", "left"}, {"front", "right"}, {"rear", "left"}, {"rear", "right"}}) {
    const int a = index(a_name), b = index(b_name);
    if (a < 0 || b < 0) continue;
    SeamOffset s;
    s.camera_a = a_name;
    s.camera_b = b_name;
    // The seam: where the two cameras' regions touch; the distance of every pixel to it.
    cv::Mat grown_a, grown_b, to_seam;
    cv::dilate(dominant[static_cast<size_t>(a)], grown_a, cv::Mat());
    cv::dilate(dominant[static_cast<size_t>(b)], grown_b, cv::Mat());
    const cv::Mat seam = grown_a & grown_b;
    if (cv::countNonZero(seam) == 0) {
      r.seams.push_back(s);
      continue;
    }
    cv::distanceTransform(seam == 0, to_seam, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    std::vector<double> d;
    for (const cv::Point2f& p : corners[static_cast<size_t>(a)]) {
      if (!seen[static_cast<size_t>(b)].at<uint8_t>(cvRound(p.y), cvRound(p.x))) continue;
      if (to_seam.at<float>(cvRound(p.y), cvRound(p.x)) * m_per_px > o.seam_window_m) continue;
      double best = 1e9;
      for (const cv::Point2f& q : corners[static_cast<size_t>(b)]) best = std::min(best, std::hypot(p.x - q.x, p.y - q.y) * 1.0);
      if (best < 0.5 * square_px) d.push_back(best * m_per_px);
    }
    s.matches = d.size();
    s.median_m = median(d);
    s.max_m = d.empty() ? 0.0 : *std::max_element(d.begin(), d.end());
    r.seams.push_back(s);
  }
  return r;
}

}  // namespace vilivo
