#include "vilivo/core/pinhole.h"

#include <cmath>

namespace vilivo {

CameraParams Pinhole::params() const {
  return {{"fx", k_.fx}, {"fy", k_.fy}, {"cx", k_.cx}, {"cy", k_.cy}};
}

std::unique_ptr<CameraModel> Pinhole::scaled(double s) const {
  Intrinsics k = k_;
  k.fx *= s;
  k.fy *= s;
  k.cx = (k.cx + 0.5) * s - 0.5;
  k.cy = (k.cy + 0.5) * s - 0.5;
  return std::make_unique<Pinhole>(static_cast<int>(std::lround(width() * s)),
                                   static_cast<int>(std::lround(height() * s)), fovDeg(), k);
}

bool Pinhole::project(const Eigen::Vector3d& p, Eigen::Vector2d* px, Jacobian23* J) const {
  if (!(p.z() > 0.0)) return false;
  if (std::atan2(std::hypot(p.x(), p.y()), p.z()) > maxTheta()) return false;
  const double iz = 1.0 / p.z();
  (*px) << k_.fx * p.x() * iz + k_.cx, k_.fy * p.y() * iz + k_.cy;
  if (J) {
    (*J) << k_.fx * iz, 0.0, -k_.fx * p.x() * iz * iz,
            0.0, k_.fy * iz, -k_.fy * p.y() * iz * iz;
  }
  return true;
}

bool Pinhole::unprojectBearing(const Eigen::Vector2d& px, Eigen::Vector3d* bearing) const {
  const Eigen::Vector3d b =
      Eigen::Vector3d((px.x() - k_.cx) / k_.fx, (px.y() - k_.cy) / k_.fy, 1.0).normalized();
  // Up to rounding at the edge of the field of view.
  if (std::atan2(std::hypot(b.x(), b.y()), b.z()) > maxTheta() + 1e-12) return false;
  *bearing = b;
  return true;
}

}  // namespace vilivo
