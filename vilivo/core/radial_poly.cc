#include "vilivo/core/radial_poly.h"

#include "vilivo/core/radial_lens.h"

namespace vilivo {

double RadialPoly::g(double t) const { return t * (k_.k1 + t * (k_.k2 + t * (k_.k3 + t * k_.k4))); }

double RadialPoly::dg(double t) const {
  return k_.k1 + t * (2.0 * k_.k2 + t * (3.0 * k_.k3 + t * 4.0 * k_.k4));
}

CameraParams RadialPoly::params() const {
  return {{"k1", k_.k1}, {"k2", k_.k2}, {"k3", k_.k3}, {"k4", k_.k4},
          {"cx_offset", k_.cx_offset}, {"cy_offset", k_.cy_offset},
          {"aspect_ratio", k_.aspect_ratio}};
}

std::unique_ptr<CameraModel> RadialPoly::scaled(double s) const {
  Intrinsics k = k_;
  k.k1 *= s;
  k.k2 *= s;
  k.k3 *= s;
  k.k4 *= s;
  k.cx_offset *= s;
  k.cy_offset *= s;
  return std::make_unique<RadialPoly>(static_cast<int>(std::lround(width() * s)),
                                      static_cast<int>(std::lround(height() * s)), fovDeg(), k);
}

bool RadialPoly::project(const Eigen::Vector3d& p_C, Eigen::Vector2d* px, Jacobian23* J_p) const {
  return internal::projectRadial(*this, 1.0, k_.aspect_ratio, cx(), cy(), maxTheta(), p_C, px,
                                 J_p);
}

bool RadialPoly::unprojectBearing(const Eigen::Vector2d& px, Eigen::Vector3d* bearing) const {
  return internal::unprojectRadial(*this, 1.0, k_.aspect_ratio, cx(), cy(), maxTheta(), px,
                                   bearing);
}

}  // namespace vilivo
