// WoodScape's `radial_poly` fisheye model, as its calibration readme defines it: the image radius
// in pixels is a polynomial in the angle off axis,
//
//   rho(theta) = k1 theta + k2 theta^2 + k3 theta^3 + k4 theta^4,   chi = sqrt(X^2 + Y^2),
//   u = rho X / chi + cx_offset + width / 2 - 0.5,
//   v = rho Y / chi * aspect_ratio + cy_offset + height / 2 - 0.5.
//
// This is the model of WoodScape's real 190 degree surround-view cameras.
#pragma once

#include "vilivo/core/camera_model.h"

namespace vilivo {

class RadialPoly final : public CameraModel {
 public:
  struct Intrinsics {
    double k1, k2, k3, k4, cx_offset, cy_offset, aspect_ratio;
  };

  RadialPoly(int width, int height, double fov_deg, const Intrinsics& k)
      : CameraModel(width, height, fov_deg), k_(k) {}

  std::string modelName() const override { return "radial_poly"; }
  CameraParams params() const override;
  std::unique_ptr<CameraModel> scaled(double s) const override;
  bool project(const Eigen::Vector3d& p_C, Eigen::Vector2d* px,
               Jacobian23* J_p = nullptr) const override;
  const Intrinsics& intrinsics() const { return k_; }

  // The principal point in pixels.
  double cx() const { return k_.cx_offset + 0.5 * width() - 0.5; }
  double cy() const { return k_.cy_offset + 0.5 * height() - 0.5; }
  double g(double theta) const;
  double dg(double theta) const;

 protected:
  bool unprojectBearing(const Eigen::Vector2d& px, Eigen::Vector3d* bearing) const override;

 private:
  Intrinsics k_;
};

}  // namespace vilivo
