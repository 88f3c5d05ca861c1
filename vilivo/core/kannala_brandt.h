// Kannala-Brandt fisheye model with four coefficients: the parameters of OpenCV's cv::fisheye and
// Kalibr's pinhole-equi,
//
//   theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8),
//   u = fx theta_d x / r + cx,   v = fy theta_d y / r + cy,
//
// but with theta = atan2(r, z), so that directions up to and beyond 90 degrees off axis project
// (cv::fisheye goes through x / z and breaks near 180 degrees of field of view).
#pragma once

#include "vilivo/core/camera_model.h"

namespace vilivo {

class KannalaBrandt final : public CameraModel {
 public:
  struct Intrinsics {
    double fx, fy, cx, cy, k1, k2, k3, k4;
  };

  KannalaBrandt(int width, int height, double fov_deg, const Intrinsics& k)
      : CameraModel(width, height, fov_deg), k_(k) {}

  std::string modelName() const override { return "kannala_brandt"; }
  CameraParams params() const override;
  std::unique_ptr<CameraModel> scaled(double s) const override;
  bool project(const Eigen::Vector3d& p_C, Eigen::Vector2d* px,
               Jacobian23* J_p = nullptr) const override;
  const Intrinsics& intrinsics() const { return k_; }

  // theta_d(theta) and its derivative.
  double g(double theta) const;
  double dg(double theta) const;

 protected:
  bool unprojectBearing(const Eigen::Vector2d& px, Eigen::Vector3d* bearing) const override;

 private:
  Intrinsics k_;
};

}  // namespace vilivo
