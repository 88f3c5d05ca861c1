// The bird's-eye (surround-view) image and the one fixed similarity between its pixels and the
// vehicle base frame B.
//
// The image is size x size pixels covering extent x extent metres of ground (the paper: 384 px,
// 15.3 m, 0.03984 m/px), centred on the middle of the vehicle footprint; image up is vehicle
// forward (+x), image right is vehicle right (-y). Pixel centres are at integer coordinates.
#pragma once

#include <Eigen/Core>

namespace vilivo {

class BevGrid final {
 public:
  static constexpr int kPaperSize = 384;
  static constexpr double kPaperExtent = 15.3;

  // centre_B: the point of B at the image centre (the footprint centre).
  explicit BevGrid(const Eigen::Vector2d& centre_B, int size = kPaperSize,
                   double extent_m = kPaperExtent)
      : centre_B_(centre_B), size_(size), m_per_px_(extent_m / size) {}

  int size() const { return size_; }
  double metresPerPixel() const { return m_per_px_; }
  const Eigen::Vector2d& centre_B() const { return centre_B_; }

  // The ground point p_B (x, y) of the pixel (u = column, v = row).
  Eigen::Vector2d pixelToBase(const Eigen::Vector2d& uv) const {
    const double c = 0.5 * (size_ - 1);
    return {centre_B_.x() + (c - uv.y()) * m_per_px_, centre_B_.y() + (c - uv.x()) * m_per_px_};
  }
  Eigen::Vector2d baseToPixel(const Eigen::Vector2d& p_B) const {
    const double c = 0.5 * (size_ - 1);
    return {c - (p_B.y() - centre_B_.y()) / m_per_px_, c - (p_B.x() - centre_B_.x()) / m_per_px_};
  }

 private:
  Eigen::Vector2d centre_B_;
  int size_;
  double m_per_px_;
};

}  // namespace vilivo
