// The projection shared by the radially symmetric fisheye models (Kannala-Brandt, WoodScape's
// radial_poly): a direction at the angle theta off the optical axis lands at the distance g(theta)
// from the principal point, along its azimuth,
//
//   u = cx + fx * g(theta) * x / r,   v = cy + fy * g(theta) * y / r,   r = sqrt(x^2 + y^2),
//
// with theta = atan2(r, z), valid on the whole sphere (z < 0 too). The expressions below are
// written in theta so that they stay exact on the optical axis, where x / r is undefined.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace vilivo::internal {

// Lens is a type with `double g(double theta)` and `double dg(double theta)`.
template <typename Lens>
bool projectRadial(const Lens& lens, double fx, double fy, double cx, double cy, double max_theta,
                   const Eigen::Vector3d& p, Eigen::Vector2d* px,
                   Eigen::Matrix<double, 2, 3>* J) {
  const double r = std::hypot(p.x(), p.y());
  const double rho = p.norm();
  if (!(rho > 0.0)) return false;
  const double theta = std::atan2(r, p.z());
  if (!(theta <= max_theta)) return false;
  const double g = lens.g(theta);
  const double dg = lens.dg(theta);
  const double s = std::sin(theta);
  // G = g / sin(theta), the image radius per unit of r / rho; its limit on the axis is g'(0).
  const double G = s > 1e-12 ? g / s : lens.dg(0.0);
  const double ex = r > 0.0 ? p.x() / r : 1.0;
  const double ey = r > 0.0 ? p.y() / r : 0.0;
  (*px) << cx + fx * G * p.x() / rho, cy + fy * G * p.y() / rho;
  if (J) {
    // D = g' cos(theta) - g / sin(theta): finite, and 0 on the axis.
    const double D = s > 1e-12 ? dg * std::cos(theta) - G : 0.0;
    const double a = G / rho, b = D / rho, c = dg * s / rho;
    (*J) << fx * (a + ex * ex * b), fx * ex * ey * b, -fx * ex * c,
            fy * ex * ey * b, fy * (a + ey * ey * b), -fy * ey * c;
  }
  return true;
}

// Solves g(theta) = m for theta in [0, max_theta] (g increasing there, which validate() checks):
// Newton steps safeguarded by bisection, to full double precision.
template <typename Lens>
bool solveTheta(const Lens& lens, double m, double max_theta, double* theta) {
  if (!(m >= 0.0)) return false;
  if (m == 0.0) {
    *theta = 0.0;
    return true;
  }
  double lo = 0.0, hi = max_theta;
  const double g_hi = lens.g(hi);
  if (m > g_hi) {
    // The edge of the field of view itself, up to rounding.
    if (m > g_hi * (1.0 + 1e-12)) return false;
    *theta = hi;
    return true;
  }
  double t = std::min(hi, m / lens.dg(0.0) > 0.0 ? m / lens.dg(0.0) : 0.5 * hi);
  for (int it = 0; it < 100; ++it) {
    const double f = lens.g(t) - m;
    if (f > 0.0) hi = t; else lo = t;
    const double d = lens.dg(t);
    double next = d > 0.0 ? t - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - t) <= 1e-15 * std::max(1.0, t)) {
      t = next;
      break;
    }
    t = next;
  }
  *theta = t;
  return true;
}

template <typename Lens>
bool unprojectRadial(const Lens& lens, double fx, double fy, double cx, double cy,
                     double max_theta, const Eigen::Vector2d& px, Eigen::Vector3d* bearing) {
  const double mx = (px.x() - cx) / fx, my = (px.y() - cy) / fy;
  const double m = std::hypot(mx, my);
  double theta;
  if (!solveTheta(lens, m, max_theta, &theta)) return false;
  if (m == 0.0) {
    *bearing = Eigen::Vector3d::UnitZ();
    return true;
  }
  const double s = std::sin(theta);
  *bearing = Eigen::Vector3d(s * mx / m, s * my / m, std::cos(theta));
  return true;
}

}  // namespace vilivo::internal
