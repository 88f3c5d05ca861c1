#include "vilivo/core/kannala_brandt.h"

#include "vilivo/core/radial_lens.h"

namespace vilivo {

double KannalaBrandt::g(double t) const {
  const double t2 = t * t;
  return t * (1.0 + t2 * (k_.k1 + t2 * (k_.k2 + t2 * (k_.k3 + t2 * k_.k4))));
}

double KannalaBrandt::dg(double t) const {
  const double t2 = t * t;
  return 1.0 + t2 * (3.0 * k_.k1 + t2 * (5.0 * k_.k2 + t2 * (7.0 * k_.k3 + t2 * 9.0 * k_.k4)));
}

CameraParams KannalaBrandt::params() const {
  return {{"fx", k_.fx}, {"fy", k_.fy}, {"cx", k_.cx}, {"cy", k_.cy},
          {"k1", k_.k1}, {"k2", k_.k2}, {"k3", k_.k3}, {"k4", k_.k4}};
}

std::unique_ptr<CameraModel> KannalaBrandt::scaled(double s) const {
  Intrinsics k = k_;
  k.fx *= s;
  k.fy *= s;
  k.cx = (k.cx + 0.5) * s - 0.5;
  k.cy = (k.cy + 0.5) * s - 0.5;
  return std::make_unique<KannalaBrandt>(static_cast<int>(std::lround(width() * s)),
                                         static_cast<int>(std::lround(height() * s)), fovDeg(), k);
}

bool KannalaBrandt::project(const Eigen::Vector3d& p_C, Eigen::Vector2d* px,
                            Jacobian23* J_p) const {
  return internal::projectRadial(*this, k_.fx, k_.fy, k_.cx, k_.cy, maxTheta(), p_C, px, J_p);
}

bool KannalaBrandt::unprojectBearing(const Eigen::Vector2d& px, Eigen::Vector3d* bearing) const {
  return internal::unprojectRadial(*this, k_.fx, k_.fy, k_.cx, k_.cy, maxTheta(), px, bearing);
}

}  // namespace vilivo
