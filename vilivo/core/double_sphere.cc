#include "vilivo/core/double_sphere.h"

#include <cmath>

namespace vilivo {

CameraParams DoubleSphere::params() const {
  return {{"fx", k_.fx}, {"fy", k_.fy}, {"cx", k_.cx}, {"cy", k_.cy},
          {"xi", k_.xi}, {"alpha", k_.alpha}};
}

std::unique_ptr<CameraModel> DoubleSphere::scaled(double s) const {
  Intrinsics k = k_;
  k.fx *= s;
  k.fy *= s;
  k.cx = (k.cx + 0.5) * s - 0.5;
  k.cy = (k.cy + 0.5) * s - 0.5;
  return std::make_unique<DoubleSphere>(static_cast<int>(std::lround(width() * s)),
                                        static_cast<int>(std::lround(height() * s)), fovDeg(), k);
}

double DoubleSphere::projectionDomainW2() const {
  const double alpha = k_.alpha, xi = k_.xi;
  const double w1 = alpha <= 0.5 ? alpha / (1.0 - alpha) : (1.0 - alpha) / alpha;
  return (w1 + xi) / std::sqrt(2.0 * w1 * xi + xi * xi + 1.0);
}

bool DoubleSphere::project(const Eigen::Vector3d& p, Eigen::Vector2d* px, Jacobian23* J) const {
  const double xi = k_.xi, alpha = k_.alpha;
  const double d1 = p.norm();
  if (!(d1 > 0.0)) return false;
  if (std::atan2(std::hypot(p.x(), p.y()), p.z()) > maxTheta()) return false;
  if (!(p.z() > -projectionDomainW2() * d1)) return false;
  const double k = xi * d1 + p.z();
  const double d2 = std::sqrt(p.x() * p.x() + p.y() * p.y() + k * k);
  const double s = alpha * d2 + (1.0 - alpha) * k;
  if (!(s > 0.0)) return false;
  (*px) << k_.fx * p.x() / s + k_.cx, k_.fy * p.y() / s + k_.cy;
  if (J) {
    const Eigen::Vector3d dk = xi * p / d1 + Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d dd2 = (Eigen::Vector3d(p.x(), p.y(), 0.0) + k * dk) / d2;
    const Eigen::Vector3d ds = alpha * dd2 + (1.0 - alpha) * dk;
    const double inv_s = 1.0 / s;
    J->row(0) = k_.fx * (Eigen::Vector3d::UnitX() * inv_s - p.x() * ds * inv_s * inv_s).transpose();
    J->row(1) = k_.fy * (Eigen::Vector3d::UnitY() * inv_s - p.y() * ds * inv_s * inv_s).transpose();
  }
  return true;
}

bool DoubleSphere::unprojectBearing(const Eigen::Vector2d& px, Eigen::Vector3d* bearing) const {
  const double xi = k_.xi, alpha = k_.alpha;
  const double mx = (px.x() - k_.cx) / k_.fx, my = (px.y() - k_.cy) / k_.fy;
  const double r2 = mx * mx + my * my;
  if (alpha > 0.5 && r2 > 1.0 / (2.0 * alpha - 1.0)) return false;
  const double mz = (1.0 - alpha * alpha * r2) /
                    (alpha * std::sqrt(1.0 - (2.0 * alpha - 1.0) * r2) + 1.0 - alpha);
  const double disc = mz * mz + (1.0 - xi * xi) * r2;
  if (disc < 0.0) return false;
  const double scale = (mz * xi + std::sqrt(disc)) / (mz * mz + r2);
  const Eigen::Vector3d b = Eigen::Vector3d(scale * mx, scale * my, scale * mz - xi).normalized();
  if (!b.allFinite()) return false;
  // Up to rounding at the edge of the field of view.
  if (std::atan2(std::hypot(b.x(), b.y()), b.z()) > maxTheta() + 1e-12) return false;
  // The inverse is only the inverse on the projection's domain.
  if (!(b.z() > -projectionDomainW2())) return false;
  *bearing = b;
  return true;
}

}  // namespace vilivo
